// ConstantVelocityFilter: a linear Kalman filter over the leader's planar position and velocity
// with white-acceleration process noise, position measurements with their own covariance, and a
// Mahalanobis gate on each measurement. The math of the `kalman` strategy, usable on its own.
#pragma once

#include <Eigen/Core>

namespace trifuse::fusion {

class ConstantVelocityFilter {
 public:
  struct Options {
    double accel_sd_mps2 = 0.05;         ///< white-acceleration process noise per axis
    double initial_velocity_sd_mps = 0.2;
    double gate_chi2 = 13.82;            ///< innovation Mahalanobis^2 gate (2 dof, 99.9 %)
  };
  ConstantVelocityFilter() = default;
  explicit ConstantVelocityFilter(Options o) : o_(o) {}

  bool initialized() const { return initialized_; }
  /// Forgets everything (a new sequence).
  void reset() { initialized_ = false; }
  /// Starts at `z` (covariance R) with zero velocity, at time t_s.
  void initialize(double t_s, const Eigen::Vector2d& z, const Eigen::Matrix2d& R);
  /// Moves the state to t_s (no-op for t_s <= the current time).
  void predict(double t_s);
  /// Fuses a position measurement at the current time; false (state unchanged) when it falls
  /// outside the gate. `d2_out` receives its Mahalanobis^2.
  bool update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, double* d2_out = nullptr);

  double time_s() const { return t_; }
  Eigen::Vector2d position_m() const { return x_.head<2>(); }
  Eigen::Vector2d velocity_mps() const { return x_.tail<2>(); }
  Eigen::Matrix2d position_covariance_m2() const { return P_.topLeftCorner<2, 2>(); }
  const Eigen::Matrix4d& covariance() const { return P_; }

 private:
  Options o_{};
  bool initialized_ = false;
  double t_ = 0.0;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();  ///< x, y, vx, vy
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
};

}  // namespace trifuse::fusion
