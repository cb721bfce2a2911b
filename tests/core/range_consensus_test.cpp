// consensus_ranges: a majority of a ranger's fresh pings decides its reading.
#include "trifuse/core/range_consensus.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace trifuse {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One ranger per row: its latest ping, then two previous ones 0.1 and 0.2 s older.
RangeReadings readings(const std::vector<std::array<double, 3>>& rows, double latest_age_s = 0.05) {
  const auto n = static_cast<Eigen::Index>(rows.size());
  RangeReadings r;
  r.range_m.resize(n);
  r.age_s = Eigen::VectorXd::Constant(n, latest_age_s);
  r.previous_range_m.resize(n, 2);
  r.previous_age_s.resize(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    r.range_m[i] = rows[static_cast<std::size_t>(i)][0];
    for (int k = 0; k < 2; ++k) {
      r.previous_range_m(i, k) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(k + 1)];
      r.previous_age_s(i, k) = latest_age_s + 0.1 * (k + 1);
    }
  }
  return r;
}

TEST(RangeConsensus, AnIsolatedOutlierDropoutOrGhostGivesWayToTheMajority) {
  const RangeReadings in = readings({{1.40, 1.42, 1.41},    // agreeing: the median
                                     {4.21, 1.35, 1.36},    // latest an outlier: the other two
                                     {kNaN, 2.00, 2.02},    // latest a dropout: the other two
                                     {kNaN, kNaN, 1.30},    // mostly silent: no echo
                                     {0.50, 1.00, 2.00}});  // no majority: the latest
  RangeReadings out;
  ASSERT_FALSE(consensus_ranges(in, RangeConsensusOptions{}, out).has_value());
  ASSERT_EQ(out.range_m.size(), 5);
  EXPECT_DOUBLE_EQ(out.range_m[0], 1.41);
  EXPECT_DOUBLE_EQ(out.age_s[0], 0.05);
  EXPECT_DOUBLE_EQ(out.range_m[1], 0.5 * (1.35 + 1.36));
  EXPECT_NEAR(out.age_s[1], 0.15, 1e-12);  // as old as the newest ping agreed on
  EXPECT_DOUBLE_EQ(out.range_m[2], 0.5 * (2.00 + 2.02));
  EXPECT_TRUE(std::isnan(out.range_m[3]));
  EXPECT_DOUBLE_EQ(out.age_s[3], 0.05);
  EXPECT_DOUBLE_EQ(out.range_m[4], 0.50);
  EXPECT_EQ(out.previous_range_m.size(), 0);
}

TEST(RangeConsensus, StalePingsTakeNoPartAndWithoutHistoryNothingChanges) {
  RangeReadings in = readings({{4.21, 1.35, 1.36}});
  in.previous_age_s(0, 0) = 0.7;  // beyond max_age_s: only the latest and one previous are left, 1 : 1
  RangeReadings out;
  ASSERT_FALSE(consensus_ranges(in, RangeConsensusOptions{}, out).has_value());
  EXPECT_DOUBLE_EQ(out.range_m[0], 4.21);
  RangeReadings latest_only;
  latest_only.range_m = Eigen::Vector2d(1.0, kNaN);
  latest_only.age_s = Eigen::Vector2d(0.1, 0.1);
  ASSERT_FALSE(consensus_ranges(latest_only, RangeConsensusOptions{}, out).has_value());
  EXPECT_DOUBLE_EQ(out.range_m[0], 1.0);
  EXPECT_TRUE(std::isnan(out.range_m[1]));
}

TEST(RangeConsensus, MalformedPreviousPingsAreNamed) {
  RangeReadings out;
  RangeReadings wrong_rows = readings({{1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}});
  wrong_rows.previous_range_m.conservativeResize(1, 2);
  const auto a = consensus_ranges(wrong_rows, RangeConsensusOptions{}, out);
  ASSERT_TRUE(a.has_value());
  EXPECT_NE(a->find("expected 2 rows"), std::string::npos) << *a;
  RangeReadings negative = readings({{1.0, -1.0, 1.0}});
  const auto b = consensus_ranges(negative, RangeConsensusOptions{}, out);
  ASSERT_TRUE(b.has_value());
  EXPECT_NE(b->find("ranger 0's previous ping 0"), std::string::npos) << *b;
  RangeReadings infinite_age = readings({{1.0, 1.0, 1.0}});
  infinite_age.previous_age_s(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(consensus_ranges(infinite_age, RangeConsensusOptions{}, out).has_value());
  RangeConsensusOptions o;
  o.agreement_m = -1;
  o.max_age_s = 0;
  EXPECT_EQ(o.validate().size(), 2u);
}

}  // namespace
}  // namespace trifuse
