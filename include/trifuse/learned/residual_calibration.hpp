// ResidualCalibration: the learned estimator's uncertainty, measured on held-out residuals (the
// validation part of the training split), so that coverage95 means something. The position
// covariance is the second moment of the residuals (bias included) per band of predicted range y,
// plus a floor; the direction probabilities come from d through a Gaussian kernel whose width is
// the RMS residual of d: P(k) ~ exp(-(d - d_k)^2 / (2 sigma_d^2)), d_L = 0, d_S = 0.5, d_R = 1.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace trifuse::learned {

/// One held-out prediction and its truth.
struct Residual {
  Eigen::Vector2d predicted_m;
  Eigen::Vector2d truth_m;
  double d_predicted = 0.5;
  double d_truth = 0.5;
};

struct ResidualCalibration {
  std::vector<double> band_upper_y_m;          ///< ascending upper edges; the last band is open
  std::vector<Eigen::Matrix2d> covariance_m2;  ///< one per band (band_upper_y_m.size() + 1)
  std::vector<std::size_t> band_count;         ///< residuals behind each band's covariance
  double sigma_d = 0.15;

  /// Fits the bands of `band_upper_y_m` (by predicted y). A band with fewer than `min_per_band`
  /// residuals takes the covariance of all of them. `floor_sigma_m` is added in quadrature.
  static ResidualCalibration fit(const std::vector<Residual>& residuals, std::vector<double> band_upper_y_m,
                                 std::size_t min_per_band = 20, double floor_sigma_m = 0.005,
                                 double min_sigma_d = 0.05);

  /// The covariance for a prediction at `predicted_y_m`.
  const Eigen::Matrix2d& covariance_at(double predicted_y_m) const;
  /// P(L), P(S), P(R) for a predicted d.
  std::array<double, 3> direction_prob(double d) const;

  std::string to_yaml() const;
  /// Throws ModelError naming `what` when the text is not a calibration.
  static ResidualCalibration from_yaml(const std::string& text, const std::string& what);
};

}  // namespace trifuse::learned
