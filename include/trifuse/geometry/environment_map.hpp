// EnvironmentMap: the estimators' own model of the static scene (pool floor, walls, water
// surface) as an OctoMap occupancy tree. Stereo uses it to subtract the background from its
// point cloud; the acoustic estimator casts each beam into it to predict the background echo.
// Built either from a pool-geometry description (the user's knowledge of the tank) or from the
// stereo points of target-free frames. It is not the simulator's scene: no estimator reads that.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "trifuse/core/problem.hpp"

namespace trifuse::geometry {

/// A rectangular tank open at the top and partly filled, in the world frame (floor at z = 0,
/// x in [0, size_x_m], y in [0, size_y_m]). What a user knows of the pool, not a simulator key.
struct PoolGeometry {
  double size_x_m = 2.0;
  double size_y_m = 4.0;
  double wall_height_m = 0.7;
  double water_depth_m = 0.5;  ///< the water surface is the plane z = water_depth_m

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("size_x_m", size_x_m, "tank width (world x) [m]");
    v("size_y_m", size_y_m, "tank length (world y) [m]");
    v("wall_height_m", wall_height_m, "wall height above the floor [m]");
    v("water_depth_m", water_depth_m, "water depth: the surface is z = water_depth_m [m]");
  }
};

/// How an EnvironmentMap is built.
struct EnvironmentMapOptions {
  double resolution_m = 0.02;   ///< OctoMap leaf size
  bool include_surface = true;  ///< the water surface reflects sound and light: mark it occupied
  PoolGeometry pool;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("resolution_m", resolution_m, "voxel size of the occupancy tree [m]");
    v("include_surface", include_surface, "mark the water surface as an obstacle");
    v("pool", pool, "the tank's geometry");
  }
};

/// An occupancy map of the static scene in the world frame. Copies share the (immutable) tree,
/// so one map can serve many estimator instances and threads: every const method is thread-safe.
class EnvironmentMap {
 public:
  /// Floor, four walls and (optionally) the water surface of a rectangular tank.
  static EnvironmentMap from_pool(const EnvironmentMapOptions& options);
  /// The voxels hit by `points_world_m` (e.g. stereo points of target-free frames), each point
  /// inserted as an occupied endpoint. Throws std::invalid_argument when empty.
  static EnvironmentMap from_points(const std::vector<Eigen::Vector3d>& points_world_m, double resolution_m);

  double resolution_m() const;
  /// True when the voxel holding `p_world_m` is occupied.
  bool occupied(const Eigen::Vector3d& p_world_m) const;
  /// True when an occupied voxel lies within `radius_m` of `p_world_m` (background test).
  bool near_occupied(const Eigen::Vector3d& p_world_m, double radius_m) const;
  /// Distance along the unit ray `dir_world` from `origin_world_m` to the first occupied voxel,
  /// std::nullopt when none lies within `max_range_m`.
  std::optional<double> cast_ray(const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& dir_world,
                                 double max_range_m) const;
  /// Number of occupied leaves (for tests and logs).
  std::size_t occupied_leaf_count() const;
  /// Writes the tree as an OctoMap binary file (.bt), for viewing in octovis.
  void write_binary(const std::string& path) const;

 private:
  struct Impl;
  explicit EnvironmentMap(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace trifuse::geometry
