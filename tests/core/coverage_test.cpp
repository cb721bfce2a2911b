// The one definition of coverage: the 95 % ellipse and the scale that makes errors fall inside.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "trifuse/core/coverage.hpp"

namespace trifuse {
namespace {

TEST(Coverage, TheEllipseIsTheChiSquare95PointOfTwoDegreesOfFreedom) {
  EXPECT_NEAR(kChi2TwoDof95, -2.0 * std::log(0.05), 1e-12);
  EXPECT_TRUE(inside_95_ellipse(kChi2TwoDof95));
  EXPECT_FALSE(inside_95_ellipse(std::nextafter(kChi2TwoDof95, 10.0)));
}

TEST(Coverage, TheScaleIsTheNearestRankQuantileOverTheChiSquarePoint) {
  std::vector<double> d2;
  for (int k = 100; k >= 1; --k) d2.push_back(k * kChi2TwoDof95 / 10.0);  // out of order on purpose
  EXPECT_DOUBLE_EQ(scale_to_cover(d2), 9.5);         // the 95th of 100
  EXPECT_DOUBLE_EQ(scale_to_cover(d2, 0.5), 5.0);    // the 50th
  EXPECT_DOUBLE_EQ(scale_to_cover(d2, 0.951), 9.6);  // at least 95.1 %: the 96th
  EXPECT_DOUBLE_EQ(scale_to_cover(d2, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(scale_to_cover(d2, 0.0), 0.1);    // at least the smallest one
  // With that scale exactly the share asked for lies inside the scaled ellipse.
  const double s = scale_to_cover(d2);
  int inside = 0;
  for (double v : d2) inside += inside_95_ellipse(v / s) ? 1 : 0;
  EXPECT_EQ(inside, 95);
}

TEST(Coverage, NoErrorsKeepTheCovarianceAsItIs) { EXPECT_EQ(scale_to_cover({}), 1.0); }

}  // namespace
}  // namespace trifuse
