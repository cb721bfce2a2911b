// Every registered estimator type of the build, and how the tests build one with its default
// options: a fusion strategy gets every single (non-strategy) type as its members.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "eval_fixtures.hpp"

namespace trifuse::eval::testing {

/// The registered types, without the tests' own (test_*).
inline std::vector<std::string> registered_types() {
  std::vector<std::string> out;
  for (const auto& t : builtin_registry().types())
    if (t.rfind("test_", 0) != 0) out.push_back(t);
  return out;
}

/// The fusion strategies, which need members.
inline const std::set<std::string>& strategy_types() {
  static const std::set<std::string> s = {"gated", "covariance_weighted", "kalman"};
  return s;
}

/// `{type: T}` with its default options, except that a learned network gets the options that
/// keep its training to seconds in a test (32 px input, one epoch of batches of 8).
inline YAML::Node estimator_node(const std::string& type) {
  YAML::Node node;
  node["type"] = type;
  if (type == "learned_net") {
    node["model_set"].push_back("input.size_px=32");
    node["train"]["epochs"] = 1;
    node["train"]["batch_size"] = 8;
    node["train"]["optimizer"] = "adamw";
    node["train"]["learning_rate"] = 1e-3;
    node["train"]["threads"] = 1;
    node["preprocess_workers"] = 1;
  }
  return node;
}

/// `type` on `rig` (estimator_node's options); a strategy over every single type of the build
/// (test_echo_centroid when there is none), the Kalman filter over a covariance-weighted fusion.
inline std::unique_ptr<Estimator> make_registered(const std::string& type, const SensorRig& rig) {
  YAML::Node node = estimator_node(type);
  if (strategy_types().count(type)) {
    YAML::Node members(YAML::NodeType::Sequence);
    for (const auto& t : registered_types())
      if (!strategy_types().count(t)) members.push_back(estimator_node(t));
    if (members.size() == 0) {
      YAML::Node m;
      m["type"] = "test_echo_centroid";
      register_test_estimator();
      members.push_back(m);
    }
    if (type == "kalman") {
      YAML::Node inner;
      inner["type"] = "covariance_weighted";
      inner["members"] = members;
      node["member"] = inner;
    } else {
      node["members"] = members;
    }
  }
  return builtin_registry().create(node, rig, "test of " + type);
}

}  // namespace trifuse::eval::testing
