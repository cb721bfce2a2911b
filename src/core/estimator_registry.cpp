#include "trifuse/core/estimator_registry.hpp"

#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>

#include <spdlog/spdlog.h>

#include "trifuse/core/build_info.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse {

EstimatorRegistry& EstimatorRegistry::global() {
  static EstimatorRegistry registry;
  return registry;
}

void EstimatorRegistry::add(const std::string& type, const std::string& description, Factory factory,
                            Defaults defaults) {
  if (type.empty()) throw ConfigError({"estimator registry: empty type name"});
  if (!entries_.emplace(type, Entry{description, std::move(factory), std::move(defaults)}).second)
    throw ConfigError({"estimator registry: type '" + type + "' is registered twice"});
}

bool EstimatorRegistry::contains(const std::string& type) const { return entries_.count(type) != 0; }

std::vector<std::string> EstimatorRegistry::types() const {
  std::vector<std::string> out;
  for (const auto& kv : entries_) out.push_back(kv.first);
  return out;
}

std::string EstimatorRegistry::description(const std::string& type) const {
  const auto it = entries_.find(type);
  return it == entries_.end() ? std::string() : it->second.description;
}

std::unique_ptr<Estimator> EstimatorRegistry::create(const YAML::Node& node, const SensorRig& rig,
                                                     const std::string& source, const std::string& path,
                                                     std::shared_ptr<FitMemo> fit_memo) const {
  const std::string where = config::location(source, node) + ": " + (path.empty() ? "(root)" : path);
  if (!node.IsMap()) throw ConfigError({where + ": expected a mapping with a 'type' key"});
  if (!node["type"].IsDefined() && node["file"].IsDefined()) return create_saved(node, rig, source, path, std::move(fit_memo));
  const YAML::Node type_node = node["type"];
  if (!type_node.IsDefined() || !type_node.IsScalar())
    throw ConfigError({where + ": missing key 'type'"});
  const std::string type = type_node.Scalar();
  const auto it = entries_.find(type);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& kv : entries_) known += (known.empty() ? "" : ", ") + kv.first;
    throw ConfigError({config::location(source, type_node) + ": " + (path.empty() ? "" : path + ".") +
                       "type: unknown estimator type '" + type + "' (known: " + (known.empty() ? "none" : known) + ")"});
  }
  EstimatorSpec spec;
  spec.type = type;
  const YAML::Node name = node["name"];
  if (name.IsDefined() && !name.IsScalar())
    throw ConfigError({config::location(source, name) + ": " + (path.empty() ? "" : path + ".") +
                       "name: expected a string, got " + config::detail::describe_node(name)});
  spec.name = name.IsDefined() ? name.Scalar() : type;
  spec.options = YAML::Node(YAML::NodeType::Map);
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      throw ConfigError({config::location(source, kv.first) + ": " + (path.empty() ? "" : path + ": ") +
                         "a key must be a plain name, got " + config::detail::describe_node(kv.first)});
    const std::string key = kv.first.Scalar();
    // The key node itself, not a new one: it keeps its line for the options' error messages.
    if (key != "type" && key != "name") spec.options.force_insert(kv.first, kv.second);
  }
  spec.source = source;
  spec.path = path;
  spec.rig = &rig;
  spec.registry = this;
  spec.fit_memo = std::move(fit_memo);
  return it->second.factory(spec);
}

namespace {

// The keys of the mapping `defaults` that `config` lacks, as dotted paths under `prefix` with the
// default each takes; nested mappings are compared key by key, everything else as a whole.
void absent_keys(const YAML::Node& defaults, const YAML::Node& config, const std::string& prefix,
                 std::vector<std::string>& out) {
  for (const auto& kv : defaults) {
    const std::string key = kv.first.Scalar();
    if (key == "type" || key == "name" || key == "member" || key == "members") continue;
    const YAML::Node have = config[key];
    if (!have.IsDefined()) {
      if (kv.second.IsNull()) continue;  // an optional that is unset by default
      YAML::Emitter value;
      value << YAML::Flow << kv.second;
      out.push_back(prefix + key + ": " + value.c_str());
    } else if (kv.second.IsMap() && have.IsMap()) {
      absent_keys(kv.second, have, prefix + key + ".", out);
    }
  }
}

}  // namespace

std::vector<std::string> EstimatorRegistry::absent_options(const YAML::Node& config) const {
  std::vector<std::string> out;
  if (!config.IsMap() || !config["type"].IsDefined() || !config["type"].IsScalar()) return out;
  const auto it = entries_.find(config["type"].Scalar());
  if (it != entries_.end() && it->second.defaults) absent_keys(it->second.defaults(), config, "", out);
  const auto member = [&](const YAML::Node& m, const std::string& prefix) {
    for (const std::string& k : absent_options(m)) out.push_back(prefix + k);
  };
  const YAML::Node one = config["member"], many = config["members"];  // yaml-cpp: test IsDefined() first
  if (one.IsDefined() && one.IsMap()) member(one, "member.");
  if (many.IsDefined() && many.IsSequence())
    for (std::size_t i = 0; i < many.size(); ++i) member(many[i], "members[" + std::to_string(i) + "].");
  return out;
}

namespace {

// The saved config a {file: ...} entry names: its path (relative to the naming config's directory)
// and its content, an estimator config; errors name the entry.
YAML::Node load_saved(const YAML::Node& file, const std::string& source, const std::string& prefix, std::string& saved) {
  namespace fs = std::filesystem;
  fs::path path(file.Scalar());
  if (path.is_relative() && fs::path(source).has_parent_path()) path = fs::path(source).parent_path() / path;
  saved = path.lexically_normal().string();
  YAML::Node loaded;
  try {
    loaded = config::load_file(saved);
  } catch (const ConfigError& e) {
    std::vector<std::string> problems;
    for (const auto& problem : e.problems())
      problems.push_back(config::location(source, file) + ": " + prefix + "file: " + problem);
    throw ConfigError(problems);
  }
  if (!loaded.IsMap() || !loaded["type"].IsDefined())
    throw ConfigError({saved + ": expected an estimator config {type: ..., ...} (saved by trifuse fit)"});
  return loaded;
}

// The trifuse that wrote a saved file, from trifuse fit's header comment ("# by trifuse 0.1.0
// (rev). ..."): "trifuse 0.1.0 (rev)"; "" when its first comment lines do not say.
std::string saved_by(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int n = 0; n < 8 && std::getline(in, line) && line.rfind('#', 0) == 0; ++n) {
    const auto at = line.find("by trifuse ");
    const auto end = at == std::string::npos ? at : line.find(')', at);
    if (end != std::string::npos) return line.substr(at + 3, end + 1 - (at + 3));
  }
  return "";
}

// ", saved by trifuse X (rev) and read by trifuse Y (rev)" when the file says who wrote it and
// that is not this build; "" otherwise.
std::string provenance(const std::string& path) {
  const std::string by = saved_by(path), self = build_info::version_line();
  return by.empty() || by == self ? "" : " (saved by " + by + ", read by " + self + ")";
}

}  // namespace

std::unique_ptr<Estimator> EstimatorRegistry::create_saved(const YAML::Node& node, const SensorRig& rig,
                                                           const std::string& source, const std::string& path,
                                                           std::shared_ptr<FitMemo> fit_memo) const {
  const std::string prefix = path.empty() ? "" : path + ".";
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (key != "file" && key != "name")
      throw ConfigError({config::location(source, kv.first) + ": " + prefix + key +
                         ": unknown key (a saved estimator takes only `file` and `name`)"});
  }
  const YAML::Node file = node["file"], name = node["name"];
  if (!file.IsScalar() || file.Scalar().empty())
    throw ConfigError({config::location(source, file) + ": " + prefix + "file: expected a path, got " +
                       config::detail::describe_node(file)});
  if (name.IsDefined() && !name.IsScalar())
    throw ConfigError({config::location(source, name) + ": " + prefix + "name: expected a string, got " +
                       config::detail::describe_node(name)});
  thread_local int depth = 0;  // a saved pipeline whose member names a saved config ...: stop a cycle
  if (depth >= 8)
    throw ConfigError({config::location(source, file) + ": " + prefix + "file: saved estimators nest more than 8 deep"});
  ++depth;
  struct Leave {
    ~Leave() { --depth; }
  } leave;
  std::string saved;
  YAML::Node loaded = load_saved(file, source, prefix, saved);
  if (name.IsDefined()) loaded["name"] = name.Scalar();
  // Checked once per file and process: a bench builds an estimator many times.
  static std::mutex checked_mutex;
  static std::set<std::string> checked;
  bool first = false;
  {
    const std::lock_guard<std::mutex> lock(checked_mutex);
    first = checked.insert(saved).second;
  }
  const std::vector<std::string> absent = first ? absent_options(loaded) : std::vector<std::string>{};
  if (!absent.empty()) {
    std::string list;
    for (const auto& a : absent) list += (list.empty() ? "" : ", ") + a;
    const std::string by = provenance(saved);
    spdlog::warn("{}: saved without {} option(s) this trifuse has, which take their defaults and may change what it "
                 "does{}: {}",
                 saved, absent.size(), by.empty() ? " (saved by an older version?)" : by, list);
  }
  try {
    return create(loaded, rig, saved, "", std::move(fit_memo));
  } catch (const ConfigError& e) {
    // A file another trifuse wrote may name options this one does not have: say who wrote it.
    const std::string by = provenance(saved);
    if (by.empty()) throw;
    std::vector<std::string> problems = e.problems();
    problems.push_back(saved + ": cannot be loaded as saved" + by);
    throw ConfigError(problems);
  }
}

YAML::Node estimator_config(const std::string& type, const std::string& name, const YAML::Node& options) {
  YAML::Node n(YAML::NodeType::Map);
  n["type"] = type;
  n["name"] = name;
  if (options.IsMap())
    for (const auto& kv : options) {
      const std::string key = kv.first.Scalar();
      if (key != "type" && key != "name") n[key] = kv.second;
    }
  return n;
}

}  // namespace trifuse
