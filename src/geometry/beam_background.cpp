#include "beam_background.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace trifuse::geometry {

namespace {

// Two unit vectors orthogonal to `a` and to each other.
void orthonormal_basis(const Eigen::Vector3d& a, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  const Eigen::Vector3d ref = std::abs(a.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  u = a.cross(ref).normalized();
  v = a.cross(u).normalized();
}

Eigen::Vector3d tilt(const Eigen::Vector3d& axis, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double theta,
                     double phi) {
  return (std::cos(theta) * axis + std::sin(theta) * (std::cos(phi) * u + std::sin(phi) * v)).normalized();
}

// Incidence [rad] of the ray `d` at its hit point, from the normal spanned by two probe rays.
std::optional<double> incidence_rad(const EnvironmentMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                    double t, double probe_rad, double max_range) {
  Eigen::Vector3d u, v;
  orthonormal_basis(d, u, v);
  const Eigen::Vector3d d1 = tilt(d, u, v, probe_rad, 0.0), d2 = tilt(d, u, v, probe_rad, M_PI / 2);
  const auto t1 = map.cast_ray(o, d1, max_range), t2 = map.cast_ray(o, d2, max_range);
  if (!t1 || !t2) return std::nullopt;
  const Eigen::Vector3d p0 = o + t * d, p1 = o + *t1 * d1, p2 = o + *t2 * d2;
  const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
  if (n.norm() < 1e-12) return std::nullopt;
  return std::acos(std::min(1.0, std::abs(n.normalized().dot(d))));
}

}  // namespace

std::vector<Eigen::Vector3d> cone_directions(const Eigen::Vector3d& axis, double half_angle_rad, int rings) {
  std::vector<Eigen::Vector3d> dirs{axis.normalized()};
  Eigen::Vector3d u, v;
  orthonormal_basis(dirs.front(), u, v);
  for (int k = 1; k <= rings; ++k) {
    const double theta = half_angle_rad * k / rings;
    for (int j = 0; j < 6 * k; ++j) dirs.push_back(tilt(dirs.front(), u, v, theta, 2.0 * M_PI * j / (6.0 * k)));
  }
  return dirs;
}

std::vector<BeamBackground> predict_beam_backgrounds(const EnvironmentMap& map, const SensorRig& rig,
                                                     const BeamBackgroundSampling& s) {
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  const double max_inc = s.max_incidence_deg * M_PI / 180.0, probe = s.normal_probe_deg * M_PI / 180.0;
  std::vector<BeamBackground> out;
  for (const Ranger& r : rig.rangers) {
    BeamBackground bg;
    const Eigen::Vector3d o = T * r.position_head_m;
    const Eigen::Vector3d axis = T.linear() * r.axis_head();
    for (const Eigen::Vector3d& d : cone_directions(axis, r.half_angle_deg * M_PI / 180.0, s.rings)) {
      const auto t = map.cast_ray(o, d, r.max_range_m);
      if (!t || *t < r.min_range_m) continue;
      const auto inc = incidence_rad(map, o, d, *t, probe, r.max_range_m + 1.0);
      if (!inc || *inc > max_inc) continue;
      // The first echo of a surface seen over a spread of rays is its nearest audible point.
      bg.nearest_m = std::min(bg.nearest_m, *t);
      bg.farthest_m = std::max(bg.farthest_m, *t);
    }
    out.push_back(bg);
  }
  return out;
}

}  // namespace trifuse::geometry
