#include "trifuse/core/estimator_registry.hpp"

#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse {

EstimatorRegistry& EstimatorRegistry::global() {
  static EstimatorRegistry registry;
  return registry;
}

void EstimatorRegistry::add(const std::string& type, const std::string& description, Factory factory) {
  if (type.empty()) throw ConfigError({"estimator registry: empty type name"});
  if (!entries_.emplace(type, Entry{description, std::move(factory)}).second)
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
    if (key != "type" && key != "name") spec.options[key] = kv.second;
  }
  spec.source = source;
  spec.path = path;
  spec.rig = &rig;
  spec.registry = this;
  spec.fit_memo = std::move(fit_memo);
  return it->second.factory(spec);
}

}  // namespace trifuse
