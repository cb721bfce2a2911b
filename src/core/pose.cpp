#include "trifuse/core/pose.hpp"

#include <cmath>

namespace trifuse {

namespace {
constexpr double kDeg = M_PI / 180.0;
}

Eigen::Isometry3d Pose3::isometry() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rpy_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = translation_m;
  return T;
}

Pose3 Pose3::from_isometry(const Eigen::Isometry3d& T) {
  Pose3 p;
  p.translation_m = T.translation();
  const Eigen::Matrix3d R = T.linear();
  // R = Rz(yaw) Ry(pitch) Rx(roll)
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  p.rpy_deg = Eigen::Vector3d(roll, pitch, yaw) / kDeg;
  return p;
}

}  // namespace trifuse
