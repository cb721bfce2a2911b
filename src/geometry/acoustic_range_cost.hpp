// Ceres cost functor of the acoustic estimator: one ranger's echo against the range to the
// nearest surface of the leader part it is associated with, normalized by the range noise.
#pragma once

#include <cmath>

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>

#include "leader_hull_model.hpp"
#include "trifuse/geometry/leader_hull.hpp"

namespace trifuse::geometry {

/// The value of a scalar or of a Ceres Jet (its real part).
inline double scalar_of(double x) { return x; }
template <class J>
double scalar_of(const J& jet) {
  return jet.a;
}

/// Residual (corrected echo range - model range) / sigma over the leader's position (x, y) [m].
/// `corrected_range_m` is the reading less the calibrated bias of that ranger and part.
struct EchoRangeCost {
  LeaderHullOptions hull;
  HullPart part = HullPart::kHull;
  Eigen::Vector3d ranger_world_m = Eigen::Vector3d::Zero();
  double target_z_m = 0.0;
  double heading_rad = 0.0;
  double corrected_range_m = 0.0;
  double sigma_m = 0.005;

  template <class T>
  bool operator()(const T* const position_xy, T* residual) const {
    return evaluate(position_xy, HeadingAxes(heading_rad), residual);
  }
  /// operator() with the heading's axes precomputed (they must be those of heading_rad). When
  /// `nearest_world` is given it receives the part's nearest point (world frame, 3 values).
  template <class T>
  bool evaluate(const T* const position_xy, const HeadingAxes& axes, T* residual, T* nearest_world = nullptr) const {
    const T model =
        hull_part_range(hull, part, ranger_world_m, position_xy[0], position_xy[1], target_z_m, axes, nearest_world);
    residual[0] = (T(corrected_range_m) - model) / T(sigma_m);
    return true;
  }

  /// The residual at `position_xy` and its gradient there, in closed form: the distance to the
  /// nearest surface of a convex part moves with the part's position along the unit vector from
  /// that surface point to the ranger (the envelope theorem: the nearest point's own motion
  /// does not change the distance to first order). `nearest_world` receives that point.
  double evaluate_with_gradient(const double* position_xy, const HeadingAxes& axes, double* gradient_xy,
                                double* nearest_world) const {
    const double d = hull_part_range(hull, part, ranger_world_m, position_xy[0], position_xy[1], target_z_m, axes,
                                     nearest_world);
    // The range falls as the part comes toward the ranger: d(range)/d(x, y) = -(ranger - q)_xy / d.
    const double k = d > 1e-12 ? 1.0 / (sigma_m * d) : 0.0;  // zero inside the part, as the model is flat there
    gradient_xy[0] = k * (ranger_world_m.x() - nearest_world[0]);
    gradient_xy[1] = k * (ranger_world_m.y() - nearest_world[1]);
    return (corrected_range_m - d) / sigma_m;
  }

  /// The AutoDiff cost function (one residual, one 2-vector parameter block); Ceres owns it.
  static ceres::CostFunction* create(const EchoRangeCost& cost) {
    return new ceres::AutoDiffCostFunction<EchoRangeCost, 1, 2>(new EchoRangeCost(cost));
  }
};

}  // namespace trifuse::geometry

namespace trifuse::geometry {

/// Soft beam-cone constraint on the leader's position (x, y) [m]: zero while the nearest point of
/// `part` is on the allowed side of the cone's edge, growing linearly (per `softness_rad`)
/// beyond it. `inside` = true: the part must be inside the cone (a beam that heard it);
/// false: outside (a beam that heard only the background).
struct BeamConeCost {
  LeaderHullOptions hull;
  HullPart part = HullPart::kHull;
  Eigen::Vector3d ranger_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitY();  ///< unit
  double target_z_m = 0.0;
  double heading_rad = 0.0;
  bool inside = true;
  double softness_rad = 0.01;  ///< angle beyond the edge that costs one unit

  /// The cone edge used (half-angle +- margin) [rad].
  void set_edge(double rad) {
    edge_rad_ = rad;
    cos_edge_ = std::cos(rad);
  }
  double edge_rad() const { return edge_rad_; }

  template <class T>
  bool operator()(const T* const position_xy, T* residual) const {
    return evaluate(position_xy, HeadingAxes(heading_rad), residual);
  }
  /// operator() with the heading's axes precomputed (they must be those of heading_rad).
  template <class T>
  bool evaluate(const T* const position_xy, const HeadingAxes& axes, T* residual) const {
    T q[3];
    nearest(position_xy, axes, q);
    return evaluate_nearest(q, residual);
  }
  /// The part's nearest point to the ranger (world frame) for the leader at `position_xy`.
  template <class T>
  void nearest(const T* const position_xy, const HeadingAxes& axes, T* q) const {
    hull_part_range(hull, part, ranger_world_m, position_xy[0], position_xy[1], target_z_m, axes, q);
  }
  /// The residual from the part's nearest point (world frame, as hull_part_range gives it for
  /// this cost's part, ranger, depth and heading): lets a range residual of the same part and
  /// ranger share that computation.
  template <class T>
  bool evaluate_nearest(const T* q, T* residual) const {
    using std::atan2;
    using std::sqrt;
    // Most constraints hold: decide on the cosines (no atan2) and take the angle only beyond the edge.
    const double sq[3] = {scalar_of(q[0]), scalar_of(q[1]), scalar_of(q[2])};
    if (holds(sq)) {
      residual[0] = T(0);
      return true;
    }
    const T vx = q[0] - T(ranger_world_m.x()), vy = q[1] - T(ranger_world_m.y()), vz = q[2] - T(ranger_world_m.z());
    const T dot = vx * axis_world.x() + vy * axis_world.y() + vz * axis_world.z();
    const T cx = vy * axis_world.z() - vz * axis_world.y();
    const T cy = vz * axis_world.x() - vx * axis_world.z();
    const T cz = vx * axis_world.y() - vy * axis_world.x();
    const T angle = atan2(sqrt(cx * cx + cy * cy + cz * cz + T(1e-18)), dot);
    const T excess = inside ? angle - T(edge_rad_) : T(edge_rad_) - angle;
    residual[0] = excess > T(0) ? excess / T(softness_rad) : T(0);
    return true;
  }

  /// True when the constraint holds (residual zero) for the part's nearest point `q` (world).
  bool holds(const double* q) const {
    const double vx = q[0] - ranger_world_m.x(), vy = q[1] - ranger_world_m.y(), vz = q[2] - ranger_world_m.z();
    const double dot = vx * axis_world.x() + vy * axis_world.y() + vz * axis_world.z();
    const double cos_angle = dot / std::sqrt(vx * vx + vy * vy + vz * vz + 1e-300);
    return inside ? cos_angle >= cos_edge_ : cos_angle <= cos_edge_;
  }

  static ceres::CostFunction* create(const BeamConeCost& cost) {
    return new ceres::AutoDiffCostFunction<BeamConeCost, 1, 2>(new BeamConeCost(cost));
  }

 private:
  double edge_rad_ = 0.3;
  double cos_edge_ = std::cos(edge_rad_);
};

}  // namespace trifuse::geometry
