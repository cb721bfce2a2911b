#include "trifuse/fusion/constant_velocity_filter.hpp"

#include <algorithm>

#include <Eigen/Dense>

namespace trifuse::fusion {

void ConstantVelocityFilter::reset() {
  initialized_ = false;
  scale_ = scale_mean_ = 1.0;
  scale_samples_ = std::max(1, o_.adaptive_window / 4);  // the prior scale 1 counts as a few samples
}

void ConstantVelocityFilter::initialize(double t_s, const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  x_ << z, 0.0, 0.0;
  P_.setZero();
  P_.topLeftCorner<2, 2>() = scale_ * R;
  P_.bottomRightCorner<2, 2>() = Eigen::Matrix2d::Identity() * o_.initial_velocity_sd_mps * o_.initial_velocity_sd_mps;
  t_ = t_s;
  initialized_ = true;
}

void ConstantVelocityFilter::predict(double t_s) {
  const double dt = t_s - t_;
  if (!initialized_ || !(dt > 0)) return;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  const double q = o_.accel_sd_mps2 * o_.accel_sd_mps2;
  const double a = q * dt * dt * dt * dt / 4.0, b = q * dt * dt * dt / 2.0, c = q * dt * dt;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = a;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = b;
  Q(2, 2) = Q(3, 3) = c;
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + Q;
  P_ = 0.5 * (P_ + P_.transpose());
  t_ = t_s;
}

// One sample of the scale from this innovation, alpha_k = (nu' R^-1 nu - tr(R^-1 P)) / 2 (its
// expectation is the true scale), clipped to what an innovation at the gate would give so that
// one outlier cannot blow it up; the scale is the running mean over the last `adaptive_window`
// samples (an exponential window once it is full; the prior scale 1 counts as a quarter of the
// window), within its bounds.
void ConstantVelocityFilter::learn_noise_scale(const Eigen::Vector2d& nu, const Eigen::Matrix2d& R) {
  if (o_.adaptive_window <= 0) return;
  const Eigen::LDLT<Eigen::Matrix2d> Rld(R);
  const Eigen::Matrix2d P = P_.topLeftCorner<2, 2>();
  const double sample = 0.5 * (nu.dot(Rld.solve(nu)) - Rld.solve(P).trace());
  const double cap = 0.5 * o_.gate_chi2 * scale_;
  const double s = std::clamp(sample, 0.0, cap);
  scale_samples_ = std::min(scale_samples_ + 1, o_.adaptive_window);
  scale_mean_ += (s - scale_mean_) / scale_samples_;
  scale_ = std::clamp(scale_mean_, o_.min_noise_scale, o_.max_noise_scale);
}

bool ConstantVelocityFilter::update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R_in, double* d2_out) {
  const Eigen::Matrix2d R = scale_ * R_in;
  const Eigen::Vector2d nu = z - x_.head<2>();
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + R;
  const Eigen::LDLT<Eigen::Matrix2d> Sld(S);
  const double d2 = nu.dot(Sld.solve(nu));
  if (d2_out) *d2_out = d2;
  const bool inside = d2 <= o_.gate_chi2;
  learn_noise_scale(nu, R_in);
  if (!inside) return false;
  const Eigen::Matrix<double, 4, 2> PHt = P_.leftCols<2>();
  const Eigen::Matrix<double, 4, 2> K = Sld.solve(PHt.transpose()).transpose();
  x_ += K * nu;
  // Joseph form keeps P symmetric positive definite.
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1.0;
  const Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return true;
}

}  // namespace trifuse::fusion
