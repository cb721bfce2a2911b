#include "trifuse/eval/experiment_config.hpp"

#include <filesystem>
#include <set>

#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/eval/condition.hpp"

namespace trifuse::eval {

namespace fs = std::filesystem;

std::vector<Problem> DatasetSpec::validate() const {
  Problems p;
  p.require(simulate.empty() != dir.empty(), "", "give exactly one of `simulate` (a sim config) and `dir` (a dataset)");
  p.require(dir.empty() || set.empty(), "set", "overrides apply to `simulate` only");
  return p.take();
}

std::string ProtocolSpec::result_name() const {
  if (!name.empty()) return name;
  if (type == "paper") return split == "blocked" ? "paper_blocked" : "paper";
  return type;
}

bool ProtocolSpec::cross_dataset() const {
  return type == "offgrid" || type == "pool_to_river" || type == "trajectory" || type == "faults";
}

std::vector<Problem> ProtocolSpec::validate() const {
  Problems p;
  const bool known = type == "paper" || type == "unseen_locations" || type == "field" || cross_dataset();
  p.require(known, "type",
            "unknown protocol '" + type + "' (known: paper, unseen_locations, field, offgrid, pool_to_river, trajectory, faults)");
  p.require(!cross_dataset() || !test_dataset.empty(), "test_dataset", "protocol " + type + " needs the dataset it tests on");
  p.require(cross_dataset() || test_dataset.empty(), "test_dataset", "only offgrid, pool_to_river, trajectory and faults test on another dataset");
  p.require(split == "random" || split == "blocked", "split", "must be random or blocked (got '" + split + "')");
  p.require(train_fraction > 0 && train_fraction < 1, "train_fraction",
            "must be in (0, 1) (got " + format_number(train_fraction) + ")");
  p.require(guard_s >= 0, "guard_s", "must be >= 0 (got " + format_number(guard_s) + ")");
  p.require(holdout_period >= 2, "holdout_period", "must be >= 2 (got " + std::to_string(holdout_period) + ")");
  p.require(holdout_phase >= 0 && holdout_phase < holdout_period, "holdout_phase", "must be in [0, holdout_period)");
  p.require(max_test_frames_per_case >= 0, "max_test_frames_per_case", "must be >= 0");
  p.require(test_locations == "all" || test_locations == "held_out", "test_locations",
            "must be all or held_out (got '" + test_locations + "')");
  p.require(test_locations == "all" || type == "offgrid" || type == "pool_to_river" || type == "trajectory",
            "test_locations", "held_out applies to offgrid, pool_to_river and trajectory");
  return p.take();
}

std::vector<Problem> EvalOptions::validate() const {
  Problems p;
  p.nested("envelope", envelope.validate());
  p.require(in_view_min > 0 && in_view_min <= 1, "in_view_min", "must be in (0, 1]");
  p.require(wake_rms_ratio > 0, "wake_rms_ratio", "must be > 0");
  p.require(range_noise_window_m > 0, "range_noise_window_m", "must be > 0");
  p.require(latency_threads >= 1, "latency_threads", "must be >= 1");
  return p.take();
}

std::string ExperimentConfig::fitted_dataset(const ProtocolSpec& protocol) const {
  if (!protocol.dataset.empty() || datasets.empty()) return protocol.dataset;
  return datasets.begin()->first;
}

bool ExperimentConfig::fits_on_its_test_dataset(const ProtocolSpec& protocol) const {
  return protocol.cross_dataset() && fitted_dataset(protocol) == protocol.test_dataset;
}

std::vector<Problem> ExperimentConfig::validate() const {
  Problems p;
  p.require(!name.empty(), "name", "must not be empty");
  p.require(threads >= 0, "threads", "must be >= 0 (0 = all cores)");
  p.require(parallel_fits >= 0, "parallel_fits", "must be >= 0 (0 = up to threads, 1 = one after another)");
  p.require(!datasets.empty(), "datasets", "name at least one dataset");
  for (const auto& kv : datasets) p.nested("datasets." + kv.first, kv.second.validate());
  p.require(!protocols.empty(), "protocols", "name at least one protocol");
  std::set<std::string> protocol_names;
  for (std::size_t i = 0; i < protocols.size(); ++i) {
    const std::string key = "protocols[" + std::to_string(i) + "]";
    const auto& pr = protocols[i];
    p.nested(key, pr.validate());
    if (pr.dataset.empty())
      p.require(datasets.size() == 1, key + ".dataset", "name the dataset (the experiment has several)");
    else
      p.require(datasets.count(pr.dataset) != 0, key + ".dataset", "unknown dataset '" + pr.dataset + "'");
    p.require(pr.test_dataset.empty() || datasets.count(pr.test_dataset) != 0, key + ".test_dataset",
              "unknown dataset '" + pr.test_dataset + "'");
    if (fits_on_its_test_dataset(pr))
      p.require(pr.type != "faults" && pr.test_locations == "held_out", key + ".test_locations",
                "dataset and test_dataset are both '" + pr.test_dataset +
                    "': set test_locations: held_out, so that the held-out locations are tested and the others fitted "
                    "on (faults needs its faulty twin)");
    p.require(protocol_names.insert(pr.result_name()).second, key + ".name",
              "protocol name '" + pr.result_name() + "' is used twice");
  }
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const std::string err = Condition::check(conditions[i]);
    p.require(err.empty(), "conditions[" + std::to_string(i) + "]", err);
  }
  if (!estimators.IsSequence() || estimators.size() == 0) {
    p.add("estimators", "must be a non-empty list of {type: ..., name: ...}");
  } else {
    std::set<std::string> names;
    for (std::size_t i = 0; i < estimators.size(); ++i) {
      const std::string key = "estimators[" + std::to_string(i) + "]";
      const YAML::Node e = estimators[i];
      const bool saved = e.IsMap() && !e["type"].IsDefined() && e["file"].IsDefined();
      if (!saved && (!e.IsMap() || !e["type"].IsDefined() || !e["type"].IsScalar())) {
        p.add(key, "must be a mapping with a `type`, or {file: ...} naming an estimator saved by trifuse fit");
        continue;
      }
      if (saved && !e["name"]) continue;  // named by its file: checked once the path is resolved (load)
      const std::string n = estimator_name(e);
      p.require(names.insert(n).second, key + ".name", "estimator name '" + n + "' is used twice");
    }
  }
  p.nested("eval", eval.validate());
  return p.take();
}

namespace {

// Saved estimators, in the list and in the strategies' members: the path made absolute (relative
// to the experiment file), so that every reader of the node finds the file, and the name the file
// gives filled in, so that naming one does not read it again.
void resolve_saved_estimators(YAML::Node node, const ExperimentConfig& cfg) {
  if (!node.IsMap()) return;
  if (!node["type"] && node["file"] && node["file"].IsScalar() && !node["file"].Scalar().empty()) {
    node["file"] = fs::absolute(cfg.resolve_path(node["file"].Scalar())).lexically_normal().string();
    const YAML::Node saved = saved_estimator_view(node);
    if (!node["name"] && saved.IsMap()) node["name"] = estimator_name(saved);
  }
  if (node["members"] && node["members"].IsSequence())
    for (std::size_t i = 0; i < node["members"].size(); ++i) resolve_saved_estimators(node["members"][i], cfg);
  if (node["member"]) resolve_saved_estimators(node["member"], cfg);
}

}  // namespace

ExperimentConfig ExperimentConfig::load(const std::string& path, const std::vector<std::string>& overrides) {
  const YAML::Node node = config::load_file(path);
  if (node.IsMap() && node["type"] && !node["datasets"] && !node["estimators"])
    throw ConfigError({config::location(path, node["type"]) + ": this is an estimator config (it has a `type`), not an " +
                       "experiment: name it in an experiment's estimators as {file: " + path + "}"});
  ExperimentConfig c;
  config::load_with_overrides(c, node, path, overrides);
  c.source = path;
  c.overrides = overrides;
  std::set<std::string> names;
  std::vector<std::string> problems;
  for (std::size_t i = 0; c.estimators.IsSequence() && i < c.estimators.size(); ++i) {
    resolve_saved_estimators(c.estimators[i], c);
    const std::string n = estimator_name(c.estimators[i]);
    if (!names.insert(n).second)
      problems.push_back(config::location(path, c.estimators[i]) + ": estimators[" + std::to_string(i) +
                         "].name: estimator name '" + n + "' is used twice");
  }
  if (!problems.empty()) throw ConfigError(problems);
  return c;
}

std::string estimator_name(const YAML::Node& node) {
  if (node["name"] && node["name"].IsScalar()) return node["name"].as<std::string>();
  return node["type"] && node["type"].IsScalar() ? node["type"].as<std::string>() : "";
}

YAML::Node saved_estimator_view(const YAML::Node& node) {
  if (!node.IsMap() || node["type"] || !node["file"] || !node["file"].IsScalar()) return node;
  try {
    YAML::Node saved = config::load_file(node["file"].Scalar());
    if (!saved.IsMap()) return YAML::Node();
    if (node["name"]) saved["name"] = node["name"];
    return saved;
  } catch (const std::exception&) {
    return YAML::Node();
  }
}

std::size_t find_estimator(const ExperimentConfig& cfg, const std::string& name) {
  std::string names;
  for (std::size_t i = 0; i < cfg.estimators.size(); ++i) {
    const std::string n = estimator_name(cfg.estimators[i]);
    if (name.empty() || n == name) return i;
    names += (names.empty() ? "" : ", ") + n;
  }
  throw ConfigError({cfg.source + ": no estimator" + (name.empty() ? "" : " named " + name) +
                     " (there are: " + (names.empty() ? "none" : names) + ")"});
}

const ProtocolSpec& find_protocol(const ExperimentConfig& cfg, const std::string& name) {
  std::string names;
  for (const auto& p : cfg.protocols) {
    if (name.empty() || p.result_name() == name) return p;
    names += (names.empty() ? "" : ", ") + p.result_name();
  }
  throw ConfigError({cfg.source + ": no protocol " + name + " (there are: " + (names.empty() ? "none" : names) + ")"});
}

ExperimentConfig narrowed(const ExperimentConfig& cfg, std::size_t estimator, const ProtocolSpec& protocol) {
  YAML::Node one(YAML::NodeType::Sequence);
  one.push_back(YAML::Clone(cfg.estimators[estimator]));
  ExperimentConfig out = cfg;
  out.estimators.reset(one);  // rebinds: assigning would write through to cfg's shared node
  out.protocols = {protocol};
  return out;
}

std::string ExperimentConfig::resolve_path(const std::string& p) const {
  if (p.empty() || fs::path(p).is_absolute() || source.empty()) return p;
  return (fs::path(source).parent_path() / p).lexically_normal().string();
}

}  // namespace trifuse::eval
