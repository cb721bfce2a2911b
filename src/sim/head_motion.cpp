#include "trifuse/sim/head_motion.hpp"

#include <cmath>

namespace trifuse::sim {

HeadMotion::HeadMotion(const Eigen::Isometry3d& T_world_head0, const Water& water, Rng& rng)
    : T0_(T_world_head0), amplitude_m_(water.head_heave_amplitude_m), period_s_(water.head_heave_period_s),
      phase_rad_(rng.uniform(0.0, 2.0 * M_PI)) {}

double HeadMotion::heave_m(double t_s) const {
  if (amplitude_m_ <= 0) return 0.0;
  return amplitude_m_ * std::sin(2 * M_PI * t_s / period_s_ + phase_rad_);
}

Eigen::Isometry3d HeadMotion::T_world_head_at(double t_s) const {
  Eigen::Isometry3d T = T0_;
  if (amplitude_m_ > 0) T.translation().z() += heave_m(t_s);
  return T;
}

}  // namespace trifuse::sim
