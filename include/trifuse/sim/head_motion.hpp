// HeadMotion: where the follower's sensing head is at any time of a case: fixed in the pool,
// heaving vertically in the river (Water::head_heave_amplitude_m, head_heave_period_s, a phase
// drawn per case). The one model of head motion: the Simulator hands the same T_world_head(t)
// to the camera, the rangers and the pressure ports, and no sensor model adds motion of its
// own. (The leader's motion, vibration included, is LeaderMotion's.)
#pragma once

#include <Eigen/Geometry>

#include "trifuse/sim/random.hpp"
#include "trifuse/sim/water.hpp"

namespace trifuse::sim {

class HeadMotion {
 public:
  /// `T_world_head0` is the rig's mounting pose; the heave phase is drawn from `rng` (the case's
  /// Stream::kEnvironment), uniform in [0, 2 pi), whether or not the water heaves.
  HeadMotion(const Eigen::Isometry3d& T_world_head0, const Water& water, Rng& rng);

  /// Vertical displacement of the head at t_s [m, +z up]: a sin(2 pi t / period + phase).
  double heave_m(double t_s) const;
  /// The head's pose at t_s: the mounting pose raised by heave_m(t_s).
  Eigen::Isometry3d T_world_head_at(double t_s) const;
  double phase_rad() const { return phase_rad_; }

 private:
  Eigen::Isometry3d T0_;
  double amplitude_m_, period_s_, phase_rad_;
};

}  // namespace trifuse::sim
