// The learned estimator's uncertainty: band covariances are the residuals' second moments, thin
// bands fall back to the pooled one, and d becomes probabilities that favour the nearest class.
#include "trifuse/learned/residual_calibration.hpp"

#include <gtest/gtest.h>

#include "trifuse/core/error.hpp"

namespace trifuse::learned {
namespace {

TEST(ResidualCalibration, EachBandHoldsTheSecondMomentOfItsResiduals) {
  std::vector<Residual> rs;
  for (int i = 0; i < 40; ++i) {
    const double s = i % 2 ? 1.0 : -1.0;
    rs.push_back({{1.0 + 0.02 * s, 0.7}, {1.0, 0.7}, 0.5, 0.5});        // near: 2 cm in x
    rs.push_back({{1.0, 3.0 + 0.10 * s}, {1.0, 3.0}, 0.9, 1.0});        // far: 10 cm in y
  }
  const auto c = ResidualCalibration::fit(rs, {1.3}, 20, 1e-6);
  EXPECT_NEAR(c.covariance_at(0.7)(0, 0), 0.02 * 0.02, 1e-9);
  EXPECT_NEAR(c.covariance_at(0.7)(1, 1), 0.0, 1e-9);
  EXPECT_NEAR(c.covariance_at(3.0)(1, 1), 0.10 * 0.10, 1e-9);
  EXPECT_NEAR(c.sigma_d, std::sqrt(0.5 * 0.01), 1e-12);
  const auto back = ResidualCalibration::from_yaml(c.to_yaml(), "test");
  EXPECT_TRUE(back.covariance_at(3.0).isApprox(c.covariance_at(3.0), 1e-15));
  EXPECT_EQ(back.band_count, c.band_count);
}

TEST(ResidualCalibration, AThinBandTakesThePooledCovarianceAndTheFloorIsAdded) {
  std::vector<Residual> rs;
  for (int i = 0; i < 30; ++i) rs.push_back({{1.0, 0.7 + (i % 2 ? 0.01 : -0.01)}, {1.0, 0.7}, 0.5, 0.5});
  rs.push_back({{1.0, 3.0}, {1.0, 3.0}, 0.5, 0.5});  // one far residual
  const auto c = ResidualCalibration::fit(rs, {1.3}, 20, 0.005);
  EXPECT_TRUE(c.covariance_at(3.0).isApprox(c.covariance_at(0.7) * 0 + c.covariance_m2.back(), 1e-15));
  EXPECT_EQ(c.band_count.back(), rs.size());
  EXPECT_GE(c.covariance_at(3.0)(0, 0), 0.005 * 0.005);
}

TEST(ResidualCalibration, DirectionProbabilitiesFavourTheNearestClassAndSumToOne) {
  ResidualCalibration c;
  c.band_upper_y_m = {};
  c.covariance_m2 = {Eigen::Matrix2d::Identity()};
  c.band_count = {1};
  c.sigma_d = 0.15;
  for (double d : {0.0, 0.2, 0.5, 0.8, 1.0}) {
    const auto p = c.direction_prob(d);
    EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 1e-12);
    const int nearest = static_cast<int>(std::lround(d * 2));
    for (int k = 0; k < 3; ++k)
      if (k != nearest) EXPECT_GT(p[nearest], p[k]) << "d " << d;
  }
  EXPECT_GT(c.direction_prob(0.5)[1], 0.99);
  EXPECT_THROW(ResidualCalibration::from_yaml("bands: 3", "ckpt.pt"), ModelError);
}

}  // namespace
}  // namespace trifuse::learned
