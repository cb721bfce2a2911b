// LeaderMotion: where the leader is at any time of a case: its static pose plus the frame's
// vibration, or, for the `trajectory` variant, a unicycle path that starts when the propellers
// do. Every modality samples the same motion, so camera, rangers and wake agree.
#pragma once

#include <vector>

#include "trifuse/core/ground_truth.hpp"
#include "trifuse/sim/case_plan.hpp"
#include "trifuse/sim/random.hpp"
#include "trifuse/sim/scene.hpp"

namespace trifuse::sim {

struct TrajectoryOptions;
struct VibrationOptions;

class LeaderMotion {
 public:
  /// `moving` selects the trajectory; `start_s` is when the leader starts to move; `end_s` the
  /// end of the case. Bounds (x, y) keep a moving leader inside the grid's box.
  LeaderMotion(const CaseSpec& spec, double depth_z_m, bool moving, const TrajectoryOptions& trajectory,
               const VibrationOptions& vibration, const Eigen::Vector4d& bounds_xy, double start_s, double end_s,
               Rng& rng);

  /// The pose (with vibration) at t_s.
  TargetPose pose_at(double t_s) const;
  /// The truth (no vibration) at t_s.
  GroundTruth truth_at(double t_s) const;
  bool moving() const { return moving_; }

 private:
  struct Sample {
    double x, y, heading;
  };
  Sample path_at(double t_s) const;

  CaseSpec spec_;
  double z_m_;
  bool moving_;
  double start_s_;
  double step_s_ = 0.05;
  std::vector<Sample> path_;
  double vib_amp_m_, vib_freq_hz_;
  double phase_[3];
};

}  // namespace trifuse::sim
