#include "trifuse/fusion/constant_velocity_filter.hpp"

#include <Eigen/Dense>

namespace trifuse::fusion {

void ConstantVelocityFilter::initialize(double t_s, const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  x_ << z, 0.0, 0.0;
  P_.setZero();
  P_.topLeftCorner<2, 2>() = R;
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

bool ConstantVelocityFilter::update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, double* d2_out) {
  const Eigen::Vector2d nu = z - x_.head<2>();
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + R;
  const Eigen::LDLT<Eigen::Matrix2d> Sld(S);
  const double d2 = nu.dot(Sld.solve(nu));
  if (d2_out) *d2_out = d2;
  if (!(d2 <= o_.gate_chi2)) return false;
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
