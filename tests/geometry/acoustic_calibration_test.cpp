// The acoustic estimator's covariance calibration (acoustic_calibration): the factor that puts
// 95 % of the training errors inside their 95 % ellipses, for plain covariances and for mixtures
// whose spread between optima the factor leaves alone.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "geometry/acoustic_calibration.hpp"
#include "trifuse/core/coverage.hpp"

namespace trifuse::geometry {
namespace {

// Errors of known Mahalanobis^2 against covariances of varied shape (deterministic).
std::vector<MixtureError> errors_with_d2(const std::vector<double>& d2) {
  std::vector<MixtureError> out;
  for (std::size_t i = 0; i < d2.size(); ++i) {
    MixtureError e;
    const double a = 0.01 * (1.0 + 0.1 * static_cast<double>(i % 7)), b = 0.004 * (1.0 + 0.2 * static_cast<double>(i % 3));
    e.within_m2 << a * a, 0.3 * a * b, 0.3 * a * b, b * b;
    // An error along an eigenvector direction scaled to the wanted Mahalanobis^2.
    const Eigen::Vector2d dir(std::cos(0.3 * static_cast<double>(i)), std::sin(0.3 * static_cast<double>(i)));
    e.error_m = dir * std::sqrt(d2[i] / dir.dot(e.within_m2.inverse() * dir));
    out.push_back(e);
  }
  return out;
}

TEST(AcousticCalibration, WithoutSpreadTheMixtureScaleIsThePlainOne) {
  std::vector<double> d2;
  for (int i = 0; i < 200; ++i) d2.push_back(0.05 * i + 0.01 * (i % 5));
  const auto errors = errors_with_d2(d2);
  const double plain = coverage_scale(d2);
  ASSERT_GT(plain, 0.2);
  ASSERT_LT(plain, 50.0);
  EXPECT_NEAR(mixture_coverage_scale(errors), plain, 1e-9 * plain);
  // Too few errors say nothing; a scale beyond the clamp is clamped.
  EXPECT_EQ(mixture_coverage_scale(std::vector<MixtureError>(errors.begin(), errors.begin() + 19)), 1.0);
  std::vector<double> huge(100, 5000.0);
  EXPECT_EQ(mixture_coverage_scale(errors_with_d2(huge)), 50.0);
}

TEST(AcousticCalibration, TheMixtureScaleCoversTheSharedErrorsAndNoMore) {
  // Half the errors come with a spread between optima that holds them whatever the factor; the
  // factor then needs to cover only the others, and 95 % of all are inside at it.
  std::vector<double> d2;
  for (int i = 0; i < 400; ++i) d2.push_back(0.04 * i);
  auto errors = errors_with_d2(d2);
  for (std::size_t i = 0; i < errors.size(); i += 2)
    errors[i].between_m2 = 100.0 * errors[i].error_m * errors[i].error_m.transpose() + 1e-8 * Eigen::Matrix2d::Identity();
  const double s = mixture_coverage_scale(errors);
  const double plain = coverage_scale(d2);
  EXPECT_LT(s, plain);
  auto share_inside = [&](double f) {
    int in = 0;
    for (const MixtureError& e : errors) {
      const Eigen::Matrix2d c = f * e.within_m2 + e.between_m2;
      in += inside_95_ellipse(e.error_m.dot(c.inverse() * e.error_m)) ? 1 : 0;
    }
    return static_cast<double>(in) / static_cast<double>(errors.size());
  };
  EXPECT_GE(share_inside(s * (1 + 1e-6)), 0.95);
  EXPECT_LT(share_inside(s * 0.98), 0.95);
}

}  // namespace
}  // namespace trifuse::geometry
