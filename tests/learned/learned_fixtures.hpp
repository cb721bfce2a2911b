// Fixtures shared by the learned layer's tests: observations held in memory, a small network
// configuration, and a synthetic labelled source.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "trifuse/core/labelled_source.hpp"
#include "trifuse/learned/network_config.hpp"

namespace trifuse::learned::testing {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Observations held in memory; counts the passes over it.
class VectorSource : public LabelledSource {
 public:
  std::vector<std::pair<Observation, GroundTruth>> items;
  mutable int passes = 0;
  std::size_t size() const override { return items.size(); }
  void for_each(const Visitor& visit) const override {
    ++passes;
    for (const auto& [o, t] : items) visit(o, t);
  }
};

inline NetworkConfig small_config() {
  NetworkConfig cfg;
  cfg.input.size_px = 32;
  cfg.acoustic_features = AcousticFeatures::kHeatmapAndRanges;
  return cfg;
}

inline Observation observation(int k, int case_index) {
  cv::RNG rng(static_cast<std::uint64_t>(1000 * case_index + k));
  Observation o;
  o.source = "case" + std::to_string(case_index);
  StereoImages s;
  s.left = cv::Mat(48, 64, CV_8UC3);
  rng.fill(s.left, cv::RNG::UNIFORM, 0, 256);
  s.right = s.left.clone();
  o.stereo = s;
  RangeReadings r;
  r.range_m = Eigen::VectorXd(4);
  for (int j = 0; j < 4; ++j) r.range_m[j] = j == 0 ? kNaN : 1.0 + 0.3 * case_index + rng.gaussian(0.01);
  r.age_s = Eigen::VectorXd::Zero(4);
  o.ranges = r;
  PressureWindow p;
  p.p_rel_pa = Eigen::MatrixXd::Random(9, 64) * 50.0;
  p.period_s = 0.5;
  o.pressure = p;
  return o;
}

inline VectorSource source(int cases, int per_case) {
  VectorSource src;
  for (int c = 0; c < cases; ++c)
    for (int k = 0; k < per_case; ++k) {
      GroundTruth t;
      t.x_m = 0.4 + 0.2 * c;
      t.y_m = 0.7 + k * 0.01;
      t.direction = static_cast<Direction>(c % 3);
      src.items.push_back({observation(k, c), t});
    }
  return src;
}

}  // namespace trifuse::learned::testing
