// Conditions: the named slices of the test set.
#include <cmath>

#include <gtest/gtest.h>

#include "trifuse/core/error.hpp"
#include "trifuse/eval/condition.hpp"

namespace trifuse::eval {
namespace {

ConditionInput at(double y, int beams = 0, double in_view = 0.0, double wake = 0.0) {
  return {1.0, y, beams, in_view, wake};
}

TEST(Condition, NearFarAndRows) {
  EXPECT_TRUE(Condition::parse("near").matches(at(0.7)));
  EXPECT_TRUE(Condition::parse("near").matches(at(0.9)));
  EXPECT_FALSE(Condition::parse("near").matches(at(1.7)));
  EXPECT_TRUE(Condition::parse("far").matches(at(3.1)));
  EXPECT_FALSE(Condition::parse("far").matches(at(0.9)));
  EXPECT_TRUE(Condition::parse("y190").matches(at(1.9)));
  EXPECT_FALSE(Condition::parse("y190").matches(at(1.7)));
  EXPECT_EQ(row_name(0.7), "y070");
  EXPECT_EQ(row_name(3.1), "y310");
}

TEST(Condition, VisibilityAndConjunctions) {
  const ConditionThresholds th{0.5, 2.0};
  EXPECT_TRUE(Condition::parse("beams>=3", th).matches(at(1.9, 3)));
  EXPECT_FALSE(Condition::parse("beams>=3", th).matches(at(1.9, 2)));
  EXPECT_TRUE(Condition::parse("beams<=1", th).matches(at(1.9, 1)));
  EXPECT_TRUE(Condition::parse("beams=2", th).matches(at(1.9, 2)));
  EXPECT_TRUE(Condition::parse("in_view", th).matches(at(1.9, 0, 0.5)));
  EXPECT_FALSE(Condition::parse("in_view", th).matches(at(1.9, 0, 0.49)));
  EXPECT_TRUE(Condition::parse("out_of_view", th).matches(at(1.9, 0, 0.0)));
  EXPECT_FALSE(Condition::parse("out_of_view", th).matches(at(1.9, 0, 0.01)));
  EXPECT_TRUE(Condition::parse("wake", th).matches(at(0.7, 0, 0, 2.5)));
  EXPECT_TRUE(Condition::parse("no_wake", th).matches(at(0.7, 0, 0, std::nan(""))));
  const Condition c = Condition::parse("y<=1.9&in_view", th);
  EXPECT_TRUE(c.matches(at(1.9, 0, 1.0)));
  EXPECT_FALSE(c.matches(at(2.9, 0, 1.0)));
  EXPECT_FALSE(c.matches(at(0.9, 0, 0.2)));
  EXPECT_EQ(c.name(), "y<=1.9&in_view");
}

TEST(Condition, TheLeadersAction) {
  ConditionInput in = at(0.9, 3);
  const Condition left = Condition::parse("dir=L"), straight = Condition::parse("dir=S"),
                  right = Condition::parse("dir=R"), turned = Condition::parse("turned");
  const Condition near_left = Condition::parse("y090&beams>=3&dir=L");
  for (Direction d : {Direction::kLeft, Direction::kStraight, Direction::kRight}) {
    in.truth_direction = d;
    EXPECT_EQ(left.matches(in), d == Direction::kLeft) << to_code(d);
    EXPECT_EQ(straight.matches(in), d == Direction::kStraight) << to_code(d);
    EXPECT_EQ(right.matches(in), d == Direction::kRight) << to_code(d);
    EXPECT_EQ(turned.matches(in), d != Direction::kStraight) << to_code(d);
    EXPECT_EQ(near_left.matches(in), d == Direction::kLeft) << to_code(d);
  }
  EXPECT_FALSE(near_left.matches({1.0, 1.9, 3, 0.0, 0.0, Direction::kLeft}));
  EXPECT_NE(Condition::check("dir=X").find("dir=X"), std::string::npos);
  EXPECT_NE(Condition::check("dir=").find("dir=L, dir=S or dir=R"), std::string::npos);
}

TEST(Condition, ExpandsRowsFromTheData) {
  const auto cs = Condition::expand({"all", "rows"}, {0.7, 1.9}, {});
  ASSERT_EQ(cs.size(), 3u);
  EXPECT_EQ(cs[1].name(), "y070");
  EXPECT_EQ(cs[2].name(), "y190");
}

TEST(Condition, BadTermsAreNamed) {
  EXPECT_THROW(Condition::parse("nearby"), ConfigError);
  EXPECT_NE(Condition::check("beams>=x").find("beams>=x"), std::string::npos);
  EXPECT_NE(Condition::check("near&").find("empty term"), std::string::npos);
  EXPECT_EQ(Condition::check("rows"), "");
  EXPECT_EQ(Condition::check("near&wake"), "");
}

}  // namespace
}  // namespace trifuse::eval
