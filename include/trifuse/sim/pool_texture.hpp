// PoolTexture: the albedo of the pool's tiled floor and walls, box-filtered over a pixel's
// footprint so that distant grout lines blend instead of aliasing.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "trifuse/sim/scene.hpp"

namespace trifuse::sim {

struct PoolTextureParams {
  double tile_size_m = 0.125;
  double grout_width_m = 0.004;
  Eigen::Vector3d tile_rgb = Eigen::Vector3d(0.74, 0.84, 0.88);
  Eigen::Vector3d grout_rgb = Eigen::Vector3d(0.30, 0.33, 0.35);
  double tile_variation = 0.06;
};

class PoolTexture {
 public:
  PoolTexture(const PoolTextureParams& params, std::uint64_t seed) : p_(params), seed_(seed) {}
  /// Albedo (R, G, B) at world point `p` on a floor or wall with unit `normal`, averaged over a
  /// square footprint of side `footprint_m` on that surface.
  Eigen::Vector3d albedo(const Eigen::Vector3d& p, const Eigen::Vector3d& normal, double footprint_m) const;

 private:
  PoolTextureParams p_;
  std::uint64_t seed_;
};

}  // namespace trifuse::sim
