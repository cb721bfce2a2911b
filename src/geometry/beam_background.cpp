#include "beam_background.hpp"

#include <algorithm>
#include <cmath>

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

// True when the surface the ray `d` meets at range t faces the ranger within `max_inc_rad` of
// normal incidence. Four probe rays tilted by `probe_rad` about the ray must land within the range
// change such a surface allows (t * probe * tan(incidence)), plus the voxel quantization. A grazing
// surface (floor, side walls, the water surface from below) or an edge moves the probes' ranges
// far more.
bool faces_ranger(const EnvironmentMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t, double probe_rad,
                  double max_inc_rad, double max_range) {
  Eigen::Vector3d u, v;
  orthonormal_basis(d, u, v);
  const double allowed = 1.5 * t * std::tan(probe_rad) * std::tan(max_inc_rad) + map.resolution_m();
  for (double phi : {0.0, M_PI / 2, M_PI, 1.5 * M_PI}) {
    const auto tp = map.cast_ray(o, tilt(d, u, v, probe_rad, phi), max_range);
    if (!tp || std::abs(*tp - t) > allowed) return false;
  }
  return true;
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
      if (!faces_ranger(map, o, d, *t, probe, max_inc, r.max_range_m + 1.0)) continue;
      // The first echo of a surface seen over a spread of rays is its nearest audible point.
      bg.nearest_m = std::min(bg.nearest_m, *t);
      bg.farthest_m = std::max(bg.farthest_m, *t);
    }
    out.push_back(bg);
  }
  return out;
}

}  // namespace trifuse::geometry
