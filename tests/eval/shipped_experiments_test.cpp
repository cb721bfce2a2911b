// The experiment files the project ships (configs/experiments/*.yaml) load, name simulator
// configs that load, and build every estimator they list: a typo in one fails here, not an hour
// into a run.
#include <gtest/gtest.h>

#include <filesystem>

#include "trifuse/core/build_info.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/eval/builtin_estimators.hpp"
#include "trifuse/eval/experiment_config.hpp"
#include "trifuse/sim/sim_config.hpp"

namespace trifuse::eval {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> shipped_experiments() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(fs::path(TRIFUSE_SOURCE_DIR) / "configs/experiments"))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string problems_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    std::string all;
    for (const auto& p : e.problems()) all += p + "\n";
    return all;
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// A type the node names (its own, its members' or its member's) that this build's registry lacks.
std::string absent_type(const YAML::Node& node) {
  if (!node.IsMap()) return "";
  if (node["type"] && !builtin_registry().contains(node["type"].as<std::string>())) return node["type"].as<std::string>();
  for (const char* key : {"members", "member"}) {
    const YAML::Node child = node[key];
    if (child && child.IsSequence())
      for (const auto& m : child)
        if (auto t = absent_type(m); !t.empty()) return t;
    if (child && child.IsMap())
      if (auto t = absent_type(child); !t.empty()) return t;
  }
  return "";
}

TEST(ShippedExperiments, EachLoadsItsSimulatorConfigsAndBuildsEveryEstimator) {
  const auto files = shipped_experiments();
  ASSERT_GE(files.size(), 10u);
  const SensorRig rig = SensorRig::paper_default();
  std::size_t estimators = 0, skipped = 0;
  for (const auto& file : files) {
    ExperimentConfig cfg;
    const std::string load = problems_of([&] { cfg = ExperimentConfig::load(file); });
    ASSERT_EQ(load, "") << file;
    for (const auto& [name, spec] : cfg.datasets) {
      if (spec.simulate.empty()) continue;
      EXPECT_EQ(problems_of([&] { sim::SimConfig::load(cfg.resolve_path(spec.simulate), spec.set); }), "")
          << file << ": dataset " << name;
    }
    for (std::size_t i = 0; i < cfg.estimators.size(); ++i, ++estimators) {
      const std::string path = "estimators[" + std::to_string(i) + "]";
      // A build without a layer (-DTRIFUSE_WITH_TORCH=OFF, -DTRIFUSE_BUILD_GEOMETRY=OFF) does not
      // register its types; with every layer built, an unknown type is a typo and fails below.
      if (!(build_info::kWithTorch && build_info::kWithGeometry) && !absent_type(cfg.estimators[i]).empty()) {
        ++skipped;
        continue;
      }
      EXPECT_EQ(problems_of([&] { builtin_registry().create(cfg.estimators[i], rig, cfg.source, path); }), "")
          << file << ": " << path;
    }
  }
  EXPECT_GE(estimators, 50u) << "the ablation alone lists 36";
  if (build_info::kWithTorch && build_info::kWithGeometry) EXPECT_EQ(skipped, 0u);
}

}  // namespace
}  // namespace trifuse::eval
