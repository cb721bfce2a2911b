// Scene: the pool and the leader's tail section as geometry that rays can hit. The camera
// renderer and the ranger model both cast rays against it; the wake model reads the thrusters'
// positions from it. Simulator code only: no estimator may include this.
//
// Target frame T: origin at the centre of the propeller plane (the tail end, facing the
// follower), f = forward (the leader's heading), r = right, z up. Heading is measured from +y
// toward -x (counter-clockwise from above): f = (-sin h, cos h, 0).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/problem.hpp"

namespace trifuse::sim {

/// What a ray hit.
enum class Material : std::uint8_t { kNone, kFloor, kWall, kEndWall, kSurface, kHull, kThruster, kPropeller, kFrame };

/// True for the parts of the leader (hull, thrusters, propellers, frame).
bool is_target(Material m);

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d dir;  ///< unit
};

struct Hit {
  double t = std::numeric_limits<double>::infinity();  ///< distance along the ray [m]
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      ///< world [m]
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();     ///< unit, facing the ray origin
  Material material = Material::kNone;
  int part = -1;  ///< thruster/propeller index (0 = #1 on the left, 1 = #2 on the right), else -1
  bool hit() const { return material != Material::kNone; }
};

/// The test pool (a box open at the top, partly filled). World frame: floor at z = 0.
struct PoolGeometry {
  double size_x_m = 2.0;
  double size_y_m = 4.0;
  double wall_height_m = 0.7;
  double water_depth_m = 0.5;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("size_x_m", size_x_m, "pool width (lateral) [m]");
    v("size_y_m", size_y_m, "pool length (forward) [m]");
    v("wall_height_m", wall_height_m, "pool depth [m]");
    v("water_depth_m", water_depth_m, "water depth; the surface is at z = water_depth_m");
  }
};

/// The leader's tail section: hull, two thrusters with propellers, an aluminium profile frame.
/// Dimensions are estimates from the paper's photographs [E].
struct TargetGeometry {
  double hull_radius_m = 0.055;
  double hull_length_m = 0.30;
  double hull_gap_m = 0.01;             ///< from the propeller plane to the hull's rear cap
  double thruster_spacing_m = 0.10;     ///< between the two thruster axes [E] (jets reach the port array near by: docs/simulator/pressure.md)
  double thruster_radius_m = 0.019;     ///< motor housing
  double thruster_length_m = 0.055;
  double propeller_diameter_m = 0.045;
  double frame_half_width_m = 0.15;     ///< lateral offset of the two vertical posts
  double frame_bar_m = 0.02;            ///< square aluminium profile side
  double frame_post_s_m = 0.16;         ///< where along f the posts stand
  double frame_top_above_surface_m = 0.10;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("hull_radius_m", hull_radius_m);
    v("hull_length_m", hull_length_m);
    v("hull_gap_m", hull_gap_m, "propeller plane to hull rear cap");
    v("thruster_spacing_m", thruster_spacing_m, "distance between the two thruster axes");
    v("thruster_radius_m", thruster_radius_m);
    v("thruster_length_m", thruster_length_m);
    v("propeller_diameter_m", propeller_diameter_m);
    v("frame_half_width_m", frame_half_width_m, "lateral offset of the frame's vertical posts");
    v("frame_bar_m", frame_bar_m, "side of the square aluminium profile");
    v("frame_post_s_m", frame_post_s_m, "position of the posts along the leader's axis");
    v("frame_top_above_surface_m", frame_top_above_surface_m, "how far the frame rises above the water");
  }
};

/// Where the leader is: reference point (propeller-plane centre) and heading.
struct TargetPose {
  double x_m = 1.0;
  double y_m = 1.9;
  double z_m = 0.25;         ///< height above the floor
  double heading_rad = 0.0;  ///< from +y toward -x
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< small displacement (frame vibration)

  Eigen::Vector3d origin() const { return Eigen::Vector3d(x_m, y_m, z_m) + offset_m; }
  Eigen::Vector3d forward() const;
  Eigen::Vector3d right() const;
};

/// The pool with the leader in it, at one instant.
class Scene {
 public:
  Scene(const PoolGeometry& pool, const TargetGeometry& target, const TargetPose& pose);

  /// Nearest hit of the ray (pool surfaces and target) with t in (t_min, t_max).
  Hit intersect(const Ray& ray, double t_min = 1e-6, double t_max = std::numeric_limits<double>::infinity()) const;
  /// Nearest hit on the target only.
  Hit intersect_target(const Ray& ray, double t_min = 1e-6,
                       double t_max = std::numeric_limits<double>::infinity()) const;
  /// Nearest hit on the pool only (floor, walls, surface from below).
  Hit intersect_pool(const Ray& ray, double t_min = 1e-6) const;

  /// A sphere that contains the whole target (for culling).
  const Eigen::Vector3d& bounding_center() const { return bound_center_; }
  double bounding_radius() const { return bound_radius_; }

  /// Centre of propeller i (0 = #1 left, 1 = #2 right) and the leader's forward axis.
  Eigen::Vector3d propeller_center(int i) const;
  /// Points spread over the target's surface (deterministic), for field-of-view measures.
  std::vector<Eigen::Vector3d> surface_samples(int per_part = 200) const;

  const PoolGeometry& pool() const { return pool_; }
  const TargetGeometry& target() const { return target_; }
  const TargetPose& pose() const { return pose_; }

 private:
  struct Cylinder {
    Eigen::Vector3d a, axis;  // base centre and unit axis
    double length, radius;
    Material material;
    int part;
  };
  struct Box {
    Eigen::Vector3d center;
    Eigen::Matrix3d axes;  // columns: unit axes
    Eigen::Vector3d half;
    Material material;
  };
  struct Disc {
    Eigen::Vector3d center, normal;
    double radius;
    Material material;
    int part;
  };

  PoolGeometry pool_;
  TargetGeometry target_;
  TargetPose pose_;
  std::vector<Cylinder> cylinders_;
  std::vector<Box> boxes_;
  std::vector<Disc> discs_;
  Eigen::Vector3d bound_center_;
  double bound_radius_ = 0;
};

}  // namespace trifuse::sim
