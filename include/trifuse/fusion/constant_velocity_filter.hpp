// ConstantVelocityFilter: a linear Kalman filter over the leader's planar position and velocity
// with white-acceleration process noise, position measurements with their own covariance, and a
// Mahalanobis gate on each measurement. The math of the `kalman` strategy, usable on its own.
//
// Optionally the filter learns a scale of the measurement covariance from its own innovations
// (covariance matching, after Mehra 1972): a member whose covariance is too small shows
// innovations larger than the filter expects, E[nu' R^-1 nu] = tr(R^-1 P) + 2 alpha, and alpha,
// averaged over the last `adaptive_window` measurements, multiplies every R after it. No truth is
// needed, so an estimator calibrated on static poses stays honest on a moving leader.
//
// A member's errors are seldom white: at one pose its model errors repeat frame after frame, and
// averaging frames cannot remove them. With `bias_fraction` rho > 0 the state carries that part
// of the error, a bias b (first-order Gauss-Markov, time constant `bias_time_s`, stationary
// covariance rho R), and each measurement is z = p + b + v with v ~ N(0, (1 - rho) R). The
// position's covariance then stops near rho R instead of shrinking as 1 / frames. rho = 0 is the
// plain filter.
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
    double bias_fraction = 0.0;          ///< share rho of R that is a slowly varying bias; 0: none
    double bias_time_s = 60.0;           ///< correlation time of that bias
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
  Eigen::Vector2d velocity_mps() const { return x_.segment<2>(2); }
  /// The member's bias the filter has inferred (zero without bias_fraction).
  Eigen::Vector2d bias_m() const { return x_.tail<2>(); }
  Eigen::Matrix2d position_covariance_m2() const { return P_.topLeftCorner<2, 2>(); }
  /// Over (x, y, vx, vy, bx, by).
  const Eigen::Matrix<double, 6, 6>& covariance() const { return P_; }
  /// The scale applied to measurement covariances (1 unless adaptive).
  double noise_scale() const { return scale_; }

 private:
  Options o_{};
  bool initialized_ = false;
  double t_ = 0.0;
  Eigen::Matrix<double, 6, 1> x_ = Eigen::Matrix<double, 6, 1>::Zero();  ///< x, y, vx, vy, bx, by
  Eigen::Matrix<double, 6, 6> P_ = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix2d bias_cov_ = Eigen::Matrix2d::Zero();  ///< rho R of the last measurement (the bias's prior)
  double scale_ = 1.0;       ///< current scale of R
  double scale_mean_ = 1.0;  ///< running mean of the per-measurement scale samples
  int scale_samples_ = 1;

  void learn_noise_scale(const Eigen::Vector2d& nu, const Eigen::Matrix2d& R);
  /// H P H': the covariance of the predicted measurement p + b.
  Eigen::Matrix2d predicted_measurement_covariance() const;
};

}  // namespace trifuse::fusion
