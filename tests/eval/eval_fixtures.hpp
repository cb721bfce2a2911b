// Shared fixtures of the eval tests: a temporary directory, a small simulated dataset and a
// simple registered estimator for running the harness end to end.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "data/test_dataset.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/eval/builtin_estimators.hpp"
#include "trifuse/eval/simulated_dataset.hpp"
#include "trifuse/sim/simulator.hpp"

/// Skips a test that runs the geometry layer's estimators in a build without that layer
/// (-DTRIFUSE_BUILD_GEOMETRY=OFF); in a full build it does nothing.
#define TRIFUSE_SKIP_WITHOUT_GEOMETRY()                                            \
  if (!::trifuse::eval::builtin_registry().contains("acoustic_trilateration")) \
  GTEST_SKIP() << "built without the geometry layer"

namespace trifuse::eval::testing {

namespace fs = std::filesystem;

// The data layer's test helpers: TempDir, read_text.
using data::testing::read_text;
using data::testing::TempDir;

/// Writes `text` to `path`, creating its directory.
inline void write_text(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  data::testing::write_text(path, text);
}

/// A small sim config: x in {0.8, 1.0, 1.2}, y in {0.7, 1.9}, L/S/R, 4 frames a case.
inline std::string small_sim_config_yaml() {
  return "seed: 11\nvariant: paper\ncases:\n  grid_x_m: [0.8, 1.0, 1.2]\n  grid_y_m: [0.7, 1.9]\n"
         "timeline:\n  still_water_s: 30\n  camera_start_after_run_s: 32\n  frames_per_case: 4\n"
         "camera:\n  width_px: 160\n  height_px: 120\n";
}

/// The small dataset, simulated once per test program into a temporary directory that is
/// removed when the program exits.
inline const std::string& small_dataset_dir() {
  static std::once_flag once;
  static std::string dir;
  static struct Cleanup {
    fs::path base;
    ~Cleanup() {
      std::error_code ec;
      if (!base.empty()) fs::remove_all(base, ec);
    }
  } cleanup;
  std::call_once(once, [] {
    const fs::path base = fs::temp_directory_path() / ("trifuse_eval_small_" + std::to_string(::getpid()));
    fs::remove_all(base);
    cleanup.base = base;
    write_text((base / "small.yaml").string(), small_sim_config_yaml());
    const sim::SimConfig cfg = sim::SimConfig::load((base / "small.yaml").string());
    const sim::Simulator simulator(cfg);
    dir = (base / "data").string();
    simulate_dataset(simulator, dir);
  });
  return dir;
}

/// A real, simple acoustic estimator for harness tests: the mean of the echo points of the
/// rangers that heard something nearer than `max_range_m`, with a covariance from their spread.
class EchoCentroid : public Estimator {
 public:
  EchoCentroid(std::string name, const SensorRig& rig, double max_range_m) : name_(std::move(name)), rig_(rig), max_(max_range_m) {}
  std::string name() const override { return name_; }
  Modalities required() const override { return Modality::kAcoustic; }
  std::unique_ptr<Estimator> clone() const override { return std::make_unique<EchoCentroid>(*this); }
  void fit(const LabelledSource& train) override { fitted_ = train.size(); }
  std::size_t fitted() const { return fitted_; }

 protected:
  Estimate estimate_impl(const Observation& obs) override {
    const Eigen::Isometry3d T = rig_.T_world_head_iso();
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int n = 0;
    for (Eigen::Index i = 0; i < obs.ranges->range_m.size() && i < static_cast<Eigen::Index>(rig_.rangers.size()); ++i) {
      const double r = obs.ranges->range_m[i];
      if (!std::isfinite(r) || r > max_) continue;
      const auto& g = rig_.rangers[static_cast<std::size_t>(i)];
      sum += (T * (g.position_head_m + r * g.axis_head())).head<2>();
      ++n;
    }
    if (n == 0) return Estimate::invalid("no echo nearer than the limit");
    Estimate e;
    e.valid = true;
    e.position_world_m = sum / n;
    e.covariance_m2 = Eigen::Matrix2d::Identity() * 0.04;
    return e;
  }

 private:
  std::string name_;
  SensorRig rig_;
  double max_;
  std::size_t fitted_ = 0;
};

struct EchoCentroidOptions {
  double max_range_m = 3.3;
  template <class V>
  void fields(V& v) {
    v("max_range_m", max_range_m, "ignore echoes beyond this [m]");
  }
};

/// Registers "test_echo_centroid" in the global registry once (beside the built-in types).
inline void register_test_estimator() {
  static std::once_flag once;
  std::call_once(once, [] {
    builtin_registry().add("test_echo_centroid", "harness test estimator", [](const EstimatorSpec& s) {
      const auto o2 = config::load<EchoCentroidOptions>(s.options, s.source, s.path);
      return std::make_unique<EchoCentroid>(s.name, *s.rig, o2.max_range_m);
    });
  });
}

}  // namespace trifuse::eval::testing
