// A rigid pose as it is written in configuration files: a translation in metres and
// roll-pitch-yaw in degrees (applied as R = Rz(yaw) * Ry(pitch) * Rx(roll)).
#pragma once

#include <Eigen/Geometry>

namespace trifuse {

/// Pose of frame B in frame A (T_A_B), config-friendly. `isometry()` maps points from B to A.
struct Pose3 {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();  ///< roll about x, pitch about y, yaw about z

  Eigen::Isometry3d isometry() const;
  static Pose3 from_isometry(const Eigen::Isometry3d& T);

  template <class V>
  void fields(V& v) {
    v("translation_m", translation_m, "origin of the child frame in the parent frame [m]");
    v("rpy_deg", rpy_deg, "roll, pitch, yaw of the child frame [deg], R = Rz*Ry*Rx");
  }
};

}  // namespace trifuse
