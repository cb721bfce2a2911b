// The acoustic estimator's model of where an echo comes from: the distance from a ranger to the
// nearest surface of one part of the leader (hull, thrusters, frame posts) placed at a position
// and heading. Templated on the scalar so Ceres can differentiate it (AutoDiff Jets).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "trifuse/geometry/leader_hull.hpp"

namespace trifuse::geometry {

/// The parts of the leader that can return the first echo. "Port" is the -lateral side.
enum class HullPart : int { kHull = 0, kThrusterPort, kThrusterStarboard, kPostPort, kPostStarboard };
constexpr int kHullPartCount = 5;

/// True for the parts of the leader's body proper (not the frame).
inline bool is_body_part(HullPart p) { return static_cast<int>(p) <= static_cast<int>(HullPart::kThrusterStarboard); }

namespace hull_detail {

template <class T>
T sqrt_safe(const T& x) {
  using std::sqrt;
  return sqrt(x + T(1e-18));  // never the derivative of sqrt at 0
}

template <class T>
T max0(const T& x) {
  return x > T(0) ? x : T(0);
}

}  // namespace hull_detail

/// Lateral offset [m] of a frame post's axis from the leader's axis (port is -lateral).
inline double post_lateral_offset_m(const LeaderHullOptions& h, HullPart post) {
  return (post == HullPart::kPostPort ? -1.0 : 1.0) * h.post_lateral_m;
}

/// The leader's horizontal axes in the world for a heading (from +y toward -x): along the
/// heading (fx, fy) and lateral to its right (lx, ly). Computed once per heading, not per call.
struct HeadingAxes {
  double fx = 0, fy = 1, lx = 1, ly = 0;
  explicit HeadingAxes(double heading_rad)
      : fx(-std::sin(heading_rad)), fy(std::cos(heading_rad)), lx(std::cos(heading_rad)), ly(std::sin(heading_rad)) {}
};

/// Distance [m] from `ranger_world_m` to the nearest surface of `part` of a leader whose
/// reference point is (x, y, z_m) in the world, heading `heading_rad` (from +y toward -x).
/// When `nearest_world` is given it receives that nearest point (world frame).
template <class T>
T hull_part_range(const LeaderHullOptions& h, HullPart part, const Eigen::Vector3d& ranger_world_m, const T& x,
                  const T& y, double z_m, const HeadingAxes& axes, T* nearest_world = nullptr) {
  using hull_detail::max0;
  using hull_detail::sqrt_safe;
  const double fx = axes.fx, fy = axes.fy, lx = axes.lx, ly = axes.ly;
  const T dx = T(ranger_world_m.x()) - x;
  const T dy = T(ranger_world_m.y()) - y;
  const double dz = ranger_world_m.z() - z_m;
  const T a = dx * fx + dy * fy;  // ranger in the leader frame: along, lateral, up
  const T b = dx * lx + dy * ly;
  T an, bn, cn;                   // nearest point in the leader frame
  T dist;
  if (part == HullPart::kPostPort || part == HullPart::kPostStarboard) {
    // A vertical post spanning the water column: the nearest point is at the ranger's depth.
    const double b0 = post_lateral_offset_m(h, part);
    const T da = a - T(h.post_along_m), db = b - T(b0);
    const T rho = sqrt_safe(da * da + db * db);
    const T rp = T(0.5 * h.post_diameter_m);
    dist = max0(rho - rp);
    an = T(h.post_along_m) + da * rp / rho;
    bn = T(b0) + db * rp / rho;
    cn = T(dz);
  } else {
    // A solid cylinder along the heading: axis at lateral b0, along in [a0, a1], radius r.
    double b0 = 0.0, a0 = h.hull_start_m, a1 = h.hull_start_m + h.hull_length_m, r = 0.5 * h.hull_diameter_m;
    if (part != HullPart::kHull) {
      b0 = (part == HullPart::kThrusterPort ? -0.5 : 0.5) * h.thruster_spacing_m;
      a0 = 0.0;
      a1 = h.thruster_length_m;
      r = 0.5 * h.propeller_diameter_m;
    }
    const T db = b - T(b0);
    const T rho = sqrt_safe(db * db + T(dz * dz));
    const T da = a < T(a0) ? T(a0) - a : (a > T(a1) ? a - T(a1) : T(0));
    const T dr = max0(rho - T(r));
    dist = sqrt_safe(da * da + dr * dr);
    an = a < T(a0) ? T(a0) : (a > T(a1) ? T(a1) : a);
    const T s = rho > T(r) ? T(r) / rho : T(1);
    bn = T(b0) + db * s;
    cn = T(dz) * s;
  }
  if (nearest_world != nullptr) {
    nearest_world[0] = x + an * fx + bn * lx;
    nearest_world[1] = y + an * fy + bn * ly;
    nearest_world[2] = T(z_m) + cn;
  }
  return dist;
}

/// The same for a heading given as an angle [rad].
template <class T>
T hull_part_range(const LeaderHullOptions& h, HullPart part, const Eigen::Vector3d& ranger_world_m, const T& x,
                  const T& y, double z_m, double heading_rad, T* nearest_world = nullptr) {
  return hull_part_range(h, part, ranger_world_m, x, y, z_m, HeadingAxes(heading_rad), nearest_world);
}

/// True when the cosine of the angle between a unit beam axis and the direction from the ranger
/// to `point` exceeds `cos_edge` (a point at the ranger has cosine 1): the point is strictly
/// inside the cone of that cosine. Compared on squares, without the square root, division or acos
/// of the angle itself: the estimator's innermost test.
inline bool cos_off_axis_exceeds(const Eigen::Vector3d& ranger, const Eigen::Vector3d& axis_unit,
                                 const Eigen::Vector3d& point, double cos_edge) {
  const Eigen::Vector3d v = point - ranger;
  const double n2 = v.squaredNorm();
  if (n2 < 1e-24) return 1.0 > cos_edge;
  const double dot = axis_unit.dot(v), c2n2 = cos_edge * cos_edge * n2;
  return cos_edge >= 0 ? dot > 0 && dot * dot > c2n2 : dot >= 0 || dot * dot < c2n2;
}

/// The angle [rad] between a unit beam axis and the direction from the ranger to `point`.
inline double off_axis_rad(const Eigen::Vector3d& ranger, const Eigen::Vector3d& axis_unit, const Eigen::Vector3d& point) {
  const Eigen::Vector3d v = point - ranger;
  const double n = v.norm();
  if (n < 1e-12) return 0.0;
  return std::acos(std::clamp(axis_unit.dot(v) / n, -1.0, 1.0));
}

/// Aspect [rad, 0..pi]: angle between the leader's backward axis (-heading) and the horizontal
/// direction from its reference point to the ranger; 0 when the ranger looks straight at the tail.
inline double aspect_rad(const Eigen::Vector3d& ranger, double x, double y, const HeadingAxes& axes) {
  const double dx = ranger.x() - x, dy = ranger.y() - y;
  const double n = std::sqrt(dx * dx + dy * dy);  // std::hypot guards overflow, slowly: nothing at pool scale overflows
  if (n < 1e-12) return 0.0;
  const double bx = -axes.fx, by = -axes.fy;  // backward
  return std::acos(std::clamp((dx * bx + dy * by) / n, -1.0, 1.0));
}
inline double aspect_rad(const Eigen::Vector3d& ranger, double x, double y, double heading_rad) {
  return aspect_rad(ranger, x, y, HeadingAxes(heading_rad));
}

}  // namespace trifuse::geometry
