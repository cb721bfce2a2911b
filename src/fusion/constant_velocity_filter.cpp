#include "trifuse/fusion/constant_velocity_filter.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace trifuse::fusion {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix26d = Eigen::Matrix<double, 2, 6>;

// The measurement sees position plus bias: H = [I 0 I].
Matrix26d measurement_matrix() {
  Matrix26d H = Matrix26d::Zero();
  H(0, 0) = H(1, 1) = H(0, 4) = H(1, 5) = 1.0;
  return H;
}

}  // namespace

void ConstantVelocityFilter::reset() {
  initialized_ = false;
  scale_ = scale_mean_ = 1.0;
  scale_samples_ = std::max(1, o_.adaptive_window / 4);  // the prior scale 1 counts as a few samples
}

// The first measurement fixes p + b; the bias keeps its prior rho R, so p = z - b has covariance
// R and is anti-correlated with b.
void ConstantVelocityFilter::initialize(double t_s, const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  const double rho = o_.bias_fraction;
  const Eigen::Matrix2d Rs = scale_ * R;
  x_.setZero();
  x_.head<2>() = z;
  P_.setZero();
  P_.topLeftCorner<2, 2>() = Rs;
  P_.block<2, 2>(2, 2) = Eigen::Matrix2d::Identity() * o_.initial_velocity_sd_mps * o_.initial_velocity_sd_mps;
  bias_cov_ = rho * Rs;
  P_.block<2, 2>(4, 4) = bias_cov_;
  P_.block<2, 2>(0, 4) = P_.block<2, 2>(4, 0) = -bias_cov_;
  t_ = t_s;
  initialized_ = true;
}

void ConstantVelocityFilter::predict(double t_s) {
  const double dt = t_s - t_;
  if (!initialized_ || !(dt > 0)) return;
  Matrix6d F = Matrix6d::Identity();
  F(0, 2) = F(1, 3) = dt;
  const double phi = std::exp(-dt / o_.bias_time_s);  // the bias's Gauss-Markov decay
  F(4, 4) = F(5, 5) = phi;
  const double q = o_.accel_sd_mps2 * o_.accel_sd_mps2;
  const double a = q * dt * dt * dt * dt / 4.0, b = q * dt * dt * dt / 2.0, c = q * dt * dt;
  Matrix6d Q = Matrix6d::Zero();
  Q(0, 0) = Q(1, 1) = a;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = b;
  Q(2, 2) = Q(3, 3) = c;
  Q.block<2, 2>(4, 4) = (1.0 - phi * phi) * bias_cov_;  // keeps the bias's variance at rho R
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + Q;
  P_ = 0.5 * (P_ + P_.transpose());
  t_ = t_s;
}

Eigen::Matrix2d ConstantVelocityFilter::predicted_measurement_covariance() const {
  const Matrix26d H = measurement_matrix();
  return H * P_ * H.transpose();
}

// One sample of the scale from this innovation. With S = H P H' + alpha (1 - rho) R, the
// expectation of nu' R^-1 nu is tr(R^-1 H P H') + 2 alpha (1 - rho), so alpha_k = (nu' R^-1 nu -
// tr(R^-1 H P H')) / (2 (1 - rho)) estimates the true scale. It is clipped to what an innovation
// at the gate would give so that one outlier cannot blow it up; the scale is the running mean over
// the last `adaptive_window` samples (an exponential window once it is full; the prior scale 1
// counts as a quarter of the window), within its bounds.
void ConstantVelocityFilter::learn_noise_scale(const Eigen::Vector2d& nu, const Eigen::Matrix2d& R) {
  if (o_.adaptive_window <= 0) return;
  const Eigen::LDLT<Eigen::Matrix2d> Rld(R);
  const Eigen::Matrix2d HPH = predicted_measurement_covariance();
  const double white = 1.0 - o_.bias_fraction;
  const double sample = 0.5 * (nu.dot(Rld.solve(nu)) - Rld.solve(HPH).trace()) / white;
  const double cap = 0.5 * o_.gate_chi2 * scale_ / white;
  const double s = std::clamp(sample, 0.0, cap);
  scale_samples_ = std::min(scale_samples_ + 1, o_.adaptive_window);
  scale_mean_ += (s - scale_mean_) / scale_samples_;
  scale_ = std::clamp(scale_mean_, o_.min_noise_scale, o_.max_noise_scale);
}

bool ConstantVelocityFilter::update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R_in, double* d2_out) {
  const double rho = o_.bias_fraction;
  const Eigen::Matrix2d R = (1.0 - rho) * scale_ * R_in;  // the white part of the member's error
  const Matrix26d H = measurement_matrix();
  const Eigen::Vector2d nu = z - H * x_;
  const Eigen::Matrix2d S = predicted_measurement_covariance() + R;
  const Eigen::LDLT<Eigen::Matrix2d> Sld(S);
  const double d2 = nu.dot(Sld.solve(nu));
  if (d2_out) *d2_out = d2;
  const bool inside = d2 <= o_.gate_chi2;
  learn_noise_scale(nu, R_in);
  if (!inside) return false;
  bias_cov_ = rho * scale_ * R_in;  // the bias's prior follows the member's latest covariance
  const Eigen::Matrix<double, 6, 2> PHt = P_ * H.transpose();
  const Eigen::Matrix<double, 6, 2> K = Sld.solve(PHt.transpose()).transpose();
  x_ += K * nu;
  // Joseph form keeps P symmetric positive definite.
  const Matrix6d IKH = Matrix6d::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return true;
}

}  // namespace trifuse::fusion
