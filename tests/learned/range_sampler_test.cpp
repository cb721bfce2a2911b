#include "trifuse/learned/range_sampler.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace trifuse::learned {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(RangeSampler, StatisticsOfTheFilteredReadings) {
  CaseRangeStatistics stats(2, 0.1, 3.3);
  for (double r : {1.0, 1.2, 1.4, 3.5, kNaN}) stats.add(Eigen::Vector2d(r, r < 3 ? 3.5 : 1.0));
  const auto s = stats.finish(0.5);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].readings, 5u);
  EXPECT_EQ(s[0].valid, 3u);
  EXPECT_NEAR(s[0].mean_m, 1.2, 1e-12);
  EXPECT_NEAR(s[0].sigma_m, 0.2, 1e-12);  // sample standard deviation of 1.0, 1.2, 1.4
  EXPECT_TRUE(s[0].sees_target);          // 3 of 5 >= 0.5
  EXPECT_EQ(s[1].valid, 2u);              // the two 1.0 readings; the 3.5 wall is filtered out
  EXPECT_FALSE(s[1].sees_target);         // 2 of 5 < 0.5
}

TEST(RangeSampler, DrawsFollowTheCaseGaussianAndAreReproducible) {
  std::vector<RangerStatistics> stats(3);
  stats[0] = {100, 100, 2.0, 0.05, true};
  stats[1] = {100, 10, 1.0, 0.01, false};
  stats[2] = {100, 90, 0.5, 0.0, true};
  const GaussianRangeSampler sampler(42);
  const std::uint64_t key = case_key("x100_y290_S");
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd r = sampler.sample(stats, key, static_cast<std::uint64_t>(i));
    ASSERT_EQ(r.size(), 3);
    EXPECT_TRUE(std::isnan(r[1]));
    EXPECT_DOUBLE_EQ(r[2], 0.5);
    sum += r[0];
    sum2 += r[0] * r[0];
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 2.0, 4 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 0.05 * 0.06);
  const Eigen::VectorXd a = sampler.sample(stats, key, 7), b = GaussianRangeSampler(42).sample(stats, key, 7);
  EXPECT_EQ(a[0], b[0]);
  EXPECT_EQ(a[2], b[2]);
  EXPECT_TRUE(std::isnan(b[1]));
  EXPECT_NE(sampler.sample(stats, key, 7)[0], GaussianRangeSampler(43).sample(stats, key, 7)[0]);
  EXPECT_NE(sampler.sample(stats, key, 7)[0], sampler.sample(stats, case_key("x100_y290_L"), 7)[0]);
}

TEST(RangeSampler, CaseKeyIsStable) {
  EXPECT_EQ(case_key(""), 0xcbf29ce484222325ULL);  // FNV-1a offset basis
  EXPECT_EQ(case_key("a"), 0xaf63dc4c8601ec8cULL);  // FNV-1a of "a"
}

}  // namespace
}  // namespace trifuse::learned
