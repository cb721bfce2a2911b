// Visibility: what the truth says each sensor could see, computed by eval from the rig and the
// true pose (never by an estimator). It splits the metrics into "the sensor could see it" and
// "it could not" (docs/benchmark.md), and gives the range-only Cramer-Rao bound.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/ground_truth.hpp"
#include "trifuse/core/observation.hpp"
#include "trifuse/core/problem.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/eval/case_noise.hpp"

namespace trifuse::eval {

/// The leader's extent as eval models it: a box in the target frame (origin at the reference
/// point, the propeller plane's centre; forward along the heading), sampled on a grid.
struct TargetEnvelope {
  double forward_min_m = 0.0;   ///< from the reference point along the heading
  double forward_max_m = 0.31;  ///< hull nose
  double half_width_m = 0.075;  ///< thrusters and hull, laterally
  double half_height_m = 0.055;
  double depth_z_m = 0.25;      ///< height of the reference point above the floor
  int samples_forward = 7;
  int samples_lateral = 5;
  int samples_vertical = 3;

  /// The sample points in the world frame for a leader at `truth`.
  std::vector<Eigen::Vector3d> points_world(const GroundTruth& truth) const;
  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("forward_min_m", forward_min_m, "box start along the heading from the reference point");
    v("forward_max_m", forward_max_m, "box end along the heading");
    v("half_width_m", half_width_m, "half the box's lateral size");
    v("half_height_m", half_height_m, "half the box's height");
    v("depth_z_m", depth_z_m, "height of the reference point above the floor");
    v("samples_forward", samples_forward);
    v("samples_lateral", samples_lateral);
    v("samples_vertical", samples_vertical);
  }
};

/// Rangers (rig order) whose cone holds some envelope sample within its range limits.
std::vector<int> beams_seeing(const SensorRig& rig, const TargetEnvelope& envelope, const GroundTruth& truth);
/// Share of the envelope samples that project inside the left image, in front of the camera.
double in_view_fraction(const SensorRig& rig, const TargetEnvelope& envelope, const GroundTruth& truth);

/// Strongest port's RMS over the window divided by its still-water SD; NaN without a window.
double wake_rms_ratio(const PressureWindow& window, const CaseNoise& noise);

/// The range-only Cramer-Rao bound on the 2D position, sqrt(trace(J^-1)) with
/// J = sum over `beams` that returned a finite echo in `ranges` of u u^T / sigma^2 (u the
/// horizontal unit vector from the ranger to the reference point). std::nullopt when J is
/// singular or no beam qualifies.
std::optional<double> range_crlb_m(const SensorRig& rig, const GroundTruth& truth, const std::vector<int>& beams,
                                   const RangeReadings& ranges, const CaseNoise& noise);

}  // namespace trifuse::eval
