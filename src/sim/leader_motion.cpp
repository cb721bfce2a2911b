#include "trifuse/sim/leader_motion.hpp"

#include <algorithm>
#include <cmath>

#include "trifuse/sim/sim_config.hpp"

namespace trifuse::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
}

LeaderMotion::LeaderMotion(const CaseSpec& spec, double depth_z_m, bool moving, const TrajectoryOptions& traj,
                           const VibrationOptions& vib, const Eigen::Vector4d& bounds, double start_s, double end_s,
                           Rng& rng)
    : spec_(spec), z_m_(depth_z_m), moving_(moving), start_s_(start_s), vib_amp_m_(vib.amplitude_m),
      vib_freq_hz_(vib.frequency_hz) {
  for (double& p : phase_) p = rng.uniform(0.0, 2.0 * M_PI);
  if (!moving_) return;
  // Integrate the unicycle; reflect the heading off the box's walls.
  double x = spec.truth.x_m, y = spec.truth.y_m, h = spec.truth.heading_rad;
  const double turn = spec.truth.direction == Direction::kLeft    ? traj.turn_rate_deg_s * kDeg
                      : spec.truth.direction == Direction::kRight ? -traj.turn_rate_deg_s * kDeg
                                                                  : 0.0;
  const double wander_phase = rng.uniform(0.0, 2.0 * M_PI);
  const int n = static_cast<int>(std::ceil(std::max(0.0, end_s - start_s) / step_s_)) + 2;
  path_.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = k * step_s_;
    const double wander = traj.wander_deg * kDeg * std::sin(2 * M_PI * t / traj.wander_period_s + wander_phase);
    path_.push_back({x, y, h + wander});
    const double hh = h + wander;
    x += -std::sin(hh) * traj.speed_mps * step_s_;
    y += std::cos(hh) * traj.speed_mps * step_s_;
    h += turn * step_s_;
    if (x < bounds[0] || x > bounds[1]) {
      x = std::clamp(x, bounds[0], bounds[1]);
      h = -h;  // mirror about the y axis
    }
    if (y < bounds[2] || y > bounds[3]) {
      y = std::clamp(y, bounds[2], bounds[3]);
      h = M_PI - h;  // mirror about the x axis
    }
    h = std::remainder(h, 2 * M_PI);
  }
}

LeaderMotion::Sample LeaderMotion::path_at(double t_s) const {
  if (!moving_ || path_.empty() || t_s <= start_s_) return {spec_.truth.x_m, spec_.truth.y_m, spec_.truth.heading_rad};
  const double u = (t_s - start_s_) / step_s_;
  const std::size_t k = std::min(static_cast<std::size_t>(u), path_.size() - 2);
  const double a = std::clamp(u - static_cast<double>(k), 0.0, 1.0);
  const Sample& p = path_[k];
  const Sample& q = path_[k + 1];
  return {p.x + a * (q.x - p.x), p.y + a * (q.y - p.y), p.heading + a * std::remainder(q.heading - p.heading, 2 * M_PI)};
}

TargetPose LeaderMotion::pose_at(double t_s) const {
  const Sample s = path_at(t_s);
  TargetPose pose;
  pose.x_m = s.x;
  pose.y_m = s.y;
  pose.z_m = z_m_;
  pose.heading_rad = s.heading;
  const double w = 2 * M_PI * vib_freq_hz_ * t_s;
  pose.offset_m = vib_amp_m_ * Eigen::Vector3d(std::sin(w + phase_[0]), 0.5 * std::sin(1.618 * w + phase_[1]),
                                               0.7 * std::sin(0.777 * w + phase_[2]));
  return pose;
}

GroundTruth LeaderMotion::truth_at(double t_s) const {
  const Sample s = path_at(t_s);
  GroundTruth g = spec_.truth;
  g.x_m = s.x;
  g.y_m = s.y;
  g.heading_rad = std::remainder(s.heading, 2 * M_PI);
  return g;
}

}  // namespace trifuse::sim
