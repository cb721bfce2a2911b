// EstimatorRegistry: builds an Estimator from a YAML node by its `type:`, so that experiments
// name estimators in a config file and ablations need no code change.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/estimator.hpp"
#include "trifuse/core/fit_memo.hpp"
#include "trifuse/core/sensor_rig.hpp"

namespace trifuse {

class EstimatorRegistry;

/// What a factory receives: the estimator's name and options (the node less `type` and `name`),
/// where they came from (for error messages), and the rig it will run on.
struct EstimatorSpec {
  std::string type;
  std::string name;
  YAML::Node options;    ///< a mapping; read it with config::load so unknown keys are rejected
  std::string source;    ///< file the node came from
  std::string path;      ///< key path of the node in that file, e.g. "estimators[2]"
  const SensorRig* rig = nullptr;
  /// The registry that is building this estimator: strategies build their members through it.
  const EstimatorRegistry* registry = nullptr;
  /// Where strategies fit their members (null: each member fits itself); passed on to them.
  std::shared_ptr<FitMemo> fit_memo;
};

/// Maps type names to factories. Layers register their estimators explicitly
/// (e.g. register_geometry_estimators(registry)); nothing relies on static initialisation.
/// Threads: add() must not run concurrently with any other call; once registration is over the
/// const methods (create included) may be called from several threads at once, each with its
/// own node (yaml-cpp nodes are not safe to share across threads).
class EstimatorRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Estimator>(const EstimatorSpec&)>;
  /// The options a type's default-constructed options struct writes (config::to_yaml of it):
  /// what a config saved by an older trifuse may lack.
  using Defaults = std::function<YAML::Node()>;

  /// The process-wide registry the CLI uses.
  static EstimatorRegistry& global();

  /// Registers `type`; throws ConfigError when the type is already registered.
  /// `defaults`, when given, lets saved configs be checked for options they lack (absent_options).
  void add(const std::string& type, const std::string& description, Factory factory, Defaults defaults = {});
  bool contains(const std::string& type) const;
  /// Registered type names, sorted.
  std::vector<std::string> types() const;
  std::string description(const std::string& type) const;

  /// Builds the estimator the node describes: `{type: T, name: N (optional), ...options}`, or
  /// `{file: PATH, name: N (optional)}`, an estimator config saved by `trifuse fit` (PATH is
  /// relative to `source`'s directory; N renames it).
  /// Throws ConfigError naming the file and key path when `type` is missing or unknown (the
  /// message lists the known types) or when the factory rejects the options.
  /// `fit_memo` reaches the strategies' members, so that a member configured like an estimator
  /// fitted before on the same data is cloned from it instead of fitted again.
  std::unique_ptr<Estimator> create(const YAML::Node& node, const SensorRig& rig, const std::string& source,
                                    const std::string& path = "", std::shared_ptr<FitMemo> fit_memo = nullptr) const;

  /// The options ("dotted.key: default", the default it takes) that the estimator config
  /// `{type: T, ...}` lacks and T's defaults have, also in the inline members (`member`,
  /// `members`) of a strategy: a config saved before those options existed. Building it gives
  /// them today's defaults, which may change what it does; create() warns, once per file and
  /// process, when a saved file (`{file: ...}`) lacks any. Empty for types registered without
  /// defaults.
  std::vector<std::string> absent_options(const YAML::Node& config) const;

 private:
  std::unique_ptr<Estimator> create_saved(const YAML::Node& node, const SensorRig& rig, const std::string& source,
                                          const std::string& path, std::shared_ptr<FitMemo> fit_memo) const;
  struct Entry {
    std::string description;
    Factory factory;
    Defaults defaults;
  };
  std::map<std::string, Entry> entries_;
};

/// The estimator config `{type, name, ...options}` (`type` and `name` first; `options` is a
/// mapping), as Estimator::fitted_config returns it.
YAML::Node estimator_config(const std::string& type, const std::string& name, const YAML::Node& options);

}  // namespace trifuse
