// ConstantVelocityFilter: a linear Kalman filter over the leader's planar position and velocity
// with white-acceleration process noise, position measurements with their own covariance, and a
// Mahalanobis gate on each measurement. The math of the `kalman` strategy, usable on its own.
//
// Optionally the filter learns a scale of the measurement covariance from its own innovations
// (covariance matching, after Mehra 1972): a member whose covariance is too small shows
// innovations larger than the filter expects, E[nu' R^-1 nu] = tr(R^-1 P) + 2 alpha, and alpha,
// averaged over the last `adaptive_window` measurements, multiplies every R after it. No truth is
// needed, so an estimator calibrated on static poses stays honest on a moving leader.
#pragma once

#include <Eigen/Core>

namespace trifuse::fusion {

class ConstantVelocityFilter {
 public:
  struct Options {
    double accel_sd_mps2 = 0.05;         ///< white-acceleration process noise per axis
    double initial_velocity_sd_mps = 0.2;
    double gate_chi2 = 13.82;            ///< innovation Mahalanobis^2 gate (2 dof, 99.9 %)
    int adaptive_window = 0;             ///< measurements averaged for the noise scale; 0: off (scale 1)
    double min_noise_scale = 1.0;        ///< bounds of the learned scale of R
    double max_noise_scale = 100.0;
  };
  ConstantVelocityFilter() = default;
  explicit ConstantVelocityFilter(Options o) : o_(o) { reset(); }

  bool initialized() const { return initialized_; }
  /// Forgets everything (a new sequence), the learned noise scale included.
  void reset();
  /// Starts at `z` (covariance scale x R) with zero velocity, at time t_s.
  void initialize(double t_s, const Eigen::Vector2d& z, const Eigen::Matrix2d& R);
  /// Moves the state to t_s (no-op for t_s <= the current time).
  void predict(double t_s);
  /// Fuses a position measurement at the current time; false (state unchanged) when it falls
  /// outside the gate. `d2_out` receives its Mahalanobis^2. With the adaptive scale on, every
  /// measurement (gated or not) updates the scale after it has been gated with the old one.
  bool update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, double* d2_out = nullptr);

  double time_s() const { return t_; }
  Eigen::Vector2d position_m() const { return x_.head<2>(); }
  Eigen::Vector2d velocity_mps() const { return x_.tail<2>(); }
  Eigen::Matrix2d position_covariance_m2() const { return P_.topLeftCorner<2, 2>(); }
  const Eigen::Matrix4d& covariance() const { return P_; }
  /// The scale applied to measurement covariances (1 unless adaptive).
  double noise_scale() const { return scale_; }

 private:
  Options o_{};
  bool initialized_ = false;
  double t_ = 0.0;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();  ///< x, y, vx, vy
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
  double scale_ = 1.0;       ///< current scale of R
  double scale_mean_ = 1.0;  ///< running mean of the per-measurement scale samples
  int scale_samples_ = 1;

  void learn_noise_scale(const Eigen::Vector2d& nu, const Eigen::Matrix2d& R);
};

}  // namespace trifuse::fusion
