// Beam background: the echo each ranger hears when the leader is not in its cone, predicted by
// casting rays over the beam's cone into the estimator's EnvironmentMap of the pool.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/geometry/environment_map.hpp"

namespace trifuse::geometry {

/// The ranges at which one beam can hear the static scene: rays over its cone whose surface
/// faces the ranger within the audible incidence (a tiled wall seen near normal). Grazing
/// surfaces (floor, side walls, the water surface from below) send nothing back.
struct BeamBackground {
  double nearest_m = std::numeric_limits<double>::infinity();    ///< first audible surface
  double farthest_m = -std::numeric_limits<double>::infinity();  ///< last audible first-hit
  bool audible() const { return nearest_m <= farthest_m; }
};

/// How the cone is sampled.
struct BeamBackgroundSampling {
  int rings = 6;                   ///< rings of rays from the axis to the cone's edge (ring k has 6k rays)
  double max_incidence_deg = 30;   ///< a surface is heard when the ray meets it within this of its normal
  double normal_probe_deg = 2.0;   ///< tilt of the four probe rays that test a surface's incidence
};

/// One BeamBackground per ranger of `rig` (rig order).
std::vector<BeamBackground> predict_beam_backgrounds(const EnvironmentMap& map, const SensorRig& rig,
                                                     const BeamBackgroundSampling& sampling);

/// Unit directions over a cone about `axis` (the axis first), `rings` rings out to `half_angle_rad`.
std::vector<Eigen::Vector3d> cone_directions(const Eigen::Vector3d& axis, double half_angle_rad, int rings);

}  // namespace trifuse::geometry
