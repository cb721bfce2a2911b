#include "trifuse/eval/fit_run.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <spdlog/spdlog.h>

#include "eval/fitting.hpp"
#include "trifuse/core/atomic_file.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/data/dataset_header.hpp"
#include "trifuse/eval/builtin_estimators.hpp"

namespace trifuse::eval {

namespace {

namespace fs = std::filesystem;

// Bit for bit, NaN equal to NaN.
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

template <class M>
bool same_all(const M& a, const M& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same(a.data()[i], b.data()[i])) return false;
  return true;
}

std::string describe(const Eigen::MatrixXd& m) {
  std::ostringstream s;
  s.precision(17);
  s << m.transpose();
  return s.str();
}

// Up to `n` test observations spread evenly over the split, as (case index, frame), in order.
std::vector<std::pair<std::size_t, std::size_t>> verification_frames(const Split& split, std::size_t n) {
  std::vector<std::pair<std::size_t, std::size_t>> all;
  for (const auto& c : split.test)
    for (std::size_t f : c.frames) all.emplace_back(c.case_index, f);
  if (n == 0 || all.empty()) return {};
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const std::size_t step = std::max<std::size_t>(1, all.size() / n);
  for (std::size_t i = 0; i < all.size() && out.size() < n; i += step) out.push_back(all[i]);
  return out;
}

// The saved estimator, built from `config`, answers as `fitted` on `frames`; throws Error at the
// first difference. Both see the frames in the same order, reset at each new case.
std::size_t verify_saved(Estimator& fitted, const std::string& config, const SensorRig& rig, const OpenDataset& test,
                         const std::vector<std::pair<std::size_t, std::size_t>>& frames) {
  YAML::Node ref(YAML::NodeType::Map);
  ref["file"] = fs::path(config).filename().string();
  auto saved = builtin_registry().create(ref, rig, config);
  const data::ObservationOptions o = observation_options(fitted, Modalities::all());
  std::size_t last_case = static_cast<std::size_t>(-1);
  for (const auto& [c, f] : frames) {
    if (c != last_case) {
      fitted.reset();
      saved->reset();
      last_case = c;
    }
    const Observation obs = test.cases[c].observation(f, o);
    const std::string diff = estimate_difference(fitted.estimate(obs), saved->estimate(obs));
    if (!diff.empty())
      throw Error(config + ": the saved " + fitted.name() + " answers differently from the fitted one on case " +
                  test.reader->case_ids()[c] + " frame " + std::to_string(f) + " (" + diff +
                  "): its fitted_config() misses part of what fit() learned; nothing was written");
  }
  return frames.size();
}

// Every frame of every case, as both sides of a split (a deployment fit holds nothing out).
Split every_frame(const OpenDataset& d) {
  Split s;
  for (std::size_t c = 0; c < d.cases.size(); ++c) {
    CaseFrames f{c, {}};
    for (std::size_t i = 0; i < d.cases[c].frame_count(); ++i) f.frames.push_back(i);
    s.train.push_back(f);
  }
  s.test = s.train;
  return s;
}

std::string header_comment(const Estimator& e, const FitRunResult& r, const std::string& dataset,
                           const ExperimentConfig& cfg) {
  std::ostringstream s;
  s << "# " << e.name() << ", fitted by trifuse fit on the " << r.protocol << " of " << dataset << " ("
    << r.train_observations << " observations) of " << cfg.source << "\n"
    << "# by " << data::DatasetHeader::default_created_by() << ". Load it with {file: <this file>} wherever an\n"
    << "# estimator is configured; its fit() keeps this calibration.\n";
  return s.str();
}

}  // namespace

std::string estimate_difference(const Estimate& a, const Estimate& b) {
  if (a.valid != b.valid) return std::string("valid ") + (a.valid ? "true" : "false") + " vs " + (b.valid ? "true" : "false");
  if (a.reason != b.reason) return "invalid reasons differ: '" + a.invalid_reason + "' vs '" + b.invalid_reason + "'";
  if (!same_all(a.position_world_m, b.position_world_m))
    return "position " + describe(a.position_world_m) + " vs " + describe(b.position_world_m);
  if (!same_all(a.covariance_m2, b.covariance_m2))
    return "covariance " + describe(a.covariance_m2) + " vs " + describe(b.covariance_m2);
  for (int k = 0; k < 3; ++k)
    if (!same(a.direction_prob[k], b.direction_prob[k])) return "direction probabilities differ";
  if (!same(a.d, b.d)) return "d differs";
  if (a.heading_rad.has_value() != b.heading_rad.has_value() ||
      (a.heading_rad && !same(*a.heading_rad, *b.heading_rad)))
    return "heading differs";
  return {};
}

FitRunResult run_fit(const ExperimentConfig& cfg, const FitRequest& req, const BenchProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t index = req.estimator.empty() ? 0 : find_estimator(cfg, req.estimator);
  const ProtocolSpec& spec = find_protocol(cfg, req.protocol);
  const std::string where = "estimators[" + std::to_string(index) + "]";
  // Built once on the paper rig first, so that a bad option fails before any simulation (as in bench).
  builtin_registry().create(cfg.estimators[index], SensorRig::paper_default(), cfg.source, where);
  ProtocolData data = open_protocol(cfg, spec, req.threads);
  if (req.all_frames) {
    data.split = every_frame(data.fitted);
    data.crossed = OpenDataset{};  // checked on the frames it was fitted on
  }
  const SensorRig& rig = data.fitted.reader->header().rig;
  auto estimator = builtin_registry().create(cfg.estimators[index], rig, cfg.source, where);
  spdlog::info("fit {} on the {} of {}: {} observations", estimator->name(),
               req.all_frames ? "every frame" : spec.result_name() + " training split", data.dataset,
               data.split.train_count());
  fit_one(*estimator, data.fitted, data.split, progress);

  FitRunResult r{estimator->name(), (fs::path(req.out_dir) / "estimator.yaml").string(),
                 req.all_frames ? "every frame" : spec.result_name() + " training split", data.split.train_count()};
  // Everything goes to a staging directory beside the target, verified there, then swapped in.
  restore_interrupted_replace(req.out_dir);
  const std::string staging = temporary_path_for(req.out_dir);
  std::error_code ec;
  fs::create_directories(staging, ec);
  if (ec) throw DataError(staging + ": cannot create the output directory (" + ec.message() + ")");
  try {
    const YAML::Node node = estimator->fitted_config(staging);
    if (!node.IsMap())
      throw ConfigError({cfg.source + ": " + where + " (" + estimator->name() +
                         "): this estimator type cannot be saved; build it from its config and fit it again"});
    const std::string config = (fs::path(staging) / "estimator.yaml").string();
    write_file_atomically(config, header_comment(*estimator, r, data.dataset, cfg) + config::dump(node) + "\n");
    r.verified = verify_saved(*estimator, config, rig, data.tested(), verification_frames(data.split, req.verify));
    replace_directory(staging, req.out_dir);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace trifuse::eval
