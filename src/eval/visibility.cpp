#include "trifuse/eval/visibility.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace trifuse::eval {

std::vector<Problem> TargetEnvelope::validate() const {
  Problems p;
  p.require(forward_max_m > forward_min_m, "forward_max_m", "must be > forward_min_m");
  p.require(half_width_m > 0, "half_width_m", "must be > 0 (got " + format_number(half_width_m) + ")");
  p.require(half_height_m > 0, "half_height_m", "must be > 0 (got " + format_number(half_height_m) + ")");
  p.require(samples_forward >= 2, "samples_forward", "must be >= 2");
  p.require(samples_lateral >= 2, "samples_lateral", "must be >= 2");
  p.require(samples_vertical >= 1, "samples_vertical", "must be >= 1");
  return p.take();
}

std::vector<Eigen::Vector3d> TargetEnvelope::points_world(const GroundTruth& t) const {
  const Eigen::Vector3d f(-std::sin(t.heading_rad), std::cos(t.heading_rad), 0.0);
  const Eigen::Vector3d r(std::cos(t.heading_rad), std::sin(t.heading_rad), 0.0);
  const Eigen::Vector3d o(t.x_m, t.y_m, depth_z_m);
  auto lerp = [](double a, double b, int i, int n) { return n == 1 ? 0.5 * (a + b) : a + (b - a) * i / (n - 1); };
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(static_cast<std::size_t>(samples_forward * samples_lateral * samples_vertical));
  for (int i = 0; i < samples_forward; ++i)
    for (int j = 0; j < samples_lateral; ++j)
      for (int k = 0; k < samples_vertical; ++k)
        pts.push_back(o + lerp(forward_min_m, forward_max_m, i, samples_forward) * f +
                      lerp(-half_width_m, half_width_m, j, samples_lateral) * r +
                      lerp(-half_height_m, half_height_m, k, samples_vertical) * Eigen::Vector3d::UnitZ());
  return pts;
}

std::vector<int> beams_seeing(const SensorRig& rig, const TargetEnvelope& env, const GroundTruth& truth) {
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  const auto pts = env.points_world(truth);
  std::vector<int> out;
  for (std::size_t i = 0; i < rig.rangers.size(); ++i) {
    const Ranger& g = rig.rangers[i];
    const Eigen::Vector3d origin = T * g.position_head_m;
    const Eigen::Vector3d axis = (T.linear() * g.axis_head()).normalized();
    const double cos_half = std::cos(g.half_angle_deg * M_PI / 180.0);
    for (const auto& p : pts) {
      const Eigen::Vector3d d = p - origin;
      const double range = d.norm();
      if (range < g.min_range_m || range > g.max_range_m) continue;
      if (d.dot(axis) >= cos_half * range) {
        out.push_back(static_cast<int>(i));
        break;
      }
    }
  }
  return out;
}

double in_view_fraction(const SensorRig& rig, const TargetEnvelope& env, const GroundTruth& truth) {
  const Eigen::Isometry3d T_cam_world = (rig.T_world_head_iso() * rig.camera.T_head_left_optical()).inverse();
  const PinholeIntrinsics& k = rig.camera.intrinsics;
  const auto pts = env.points_world(truth);
  std::size_t inside = 0;
  for (const auto& p : pts) {
    const Eigen::Vector3d c = T_cam_world * p;
    if (c.z() <= 1e-6) continue;
    const double u = k.fx_px * c.x() / c.z() + k.cx_px;
    const double v = k.fy_px * c.y() / c.z() + k.cy_px;
    if (u >= -0.5 && u <= k.width_px - 0.5 && v >= -0.5 && v <= k.height_px - 0.5) ++inside;
  }
  return pts.empty() ? 0.0 : static_cast<double>(inside) / static_cast<double>(pts.size());
}

double wake_rms_ratio(const PressureWindow& w, const CaseNoise& noise) {
  if (w.p_rel_pa.size() == 0 || w.p_rel_pa.rows() != noise.still_sd_pa.size())
    return std::numeric_limits<double>::quiet_NaN();
  double best = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index i = 0; i < w.p_rel_pa.rows(); ++i) {
    const double sd = noise.still_sd_pa[i];
    if (!(sd > 0)) continue;
    const double rms = std::sqrt(w.p_rel_pa.row(i).squaredNorm() / static_cast<double>(w.p_rel_pa.cols()));
    const double ratio = rms / sd;
    if (std::isfinite(ratio) && !(ratio <= best)) best = ratio;
  }
  return best;
}

std::optional<double> range_crlb_m(const SensorRig& rig, const GroundTruth& truth, const std::vector<int>& beams,
                                   const RangeReadings& ranges, const CaseNoise& noise) {
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
  int used = 0;
  for (int b : beams) {
    if (b < 0 || b >= ranges.range_m.size() || b >= noise.range_sigma_m.size()) continue;
    const double sigma = noise.range_sigma_m[b];
    if (!std::isfinite(ranges.range_m[b]) || !(sigma > 0)) continue;
    const Eigen::Vector3d s = T * rig.rangers[static_cast<std::size_t>(b)].position_head_m;
    Eigen::Vector2d u(truth.x_m - s.x(), truth.y_m - s.y());
    if (u.norm() < 1e-9) continue;
    u.normalize();
    J += u * u.transpose() / (sigma * sigma);
    ++used;
  }
  if (used < 2) return std::nullopt;
  const double det = J.determinant();
  if (!(det > 1e-12 * J.trace() * J.trace())) return std::nullopt;
  return std::sqrt(J.inverse().trace());
}

}  // namespace trifuse::eval
