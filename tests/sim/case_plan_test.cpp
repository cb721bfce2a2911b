#include <set>

#include <gtest/gtest.h>

#include "trifuse/sim/case_plan.hpp"

namespace trifuse::sim {
namespace {

TEST(CasePlan, PaperGridHas126CasesWithThePaperIds) {
  const auto cases = plan_cases(Variant::kPaper, {}, 1);
  ASSERT_EQ(cases.size(), 126u);
  EXPECT_EQ(cases.front().id, "x040_y070_L");
  EXPECT_EQ(cases.back().id, "x160_y310_R");
  std::set<std::string> ids;
  for (const auto& c : cases) ids.insert(c.id);
  EXPECT_EQ(ids.size(), 126u);
  // L is +45 deg (toward -x), R is -45 deg.
  EXPECT_NEAR(cases[0].truth.heading_rad, M_PI / 4, 1e-12);
  EXPECT_NEAR(cases[2].truth.heading_rad, -M_PI / 4, 1e-12);
  EXPECT_EQ(cases[1].truth.heading_rad, 0.0);
}

TEST(CasePlan, FieldHasSixLocationsTimesThreeOrientations) {
  const auto cases = plan_cases(Variant::kField, {}, 1);
  EXPECT_EQ(cases.size(), 18u);
  EXPECT_EQ(cases[0].id.rfind("river_", 0), 0u);
}

TEST(CasePlan, OffgridIsInsideTheGridBoundsAndDependsOnTheSeed) {
  CasePlanOptions o;
  const auto a = plan_cases(Variant::kOffgrid, o, 5);
  const auto b = plan_cases(Variant::kOffgrid, o, 5);
  const auto c = plan_cases(Variant::kOffgrid, o, 6);
  ASSERT_EQ(a.size(), 126u);
  int off_grid = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_GE(a[i].truth.x_m, 0.4);
    EXPECT_LE(a[i].truth.x_m, 1.6);
    EXPECT_GE(a[i].truth.y_m, 0.7);
    EXPECT_LE(a[i].truth.y_m, 3.1);
    EXPECT_EQ(a[i].truth.x_m, b[i].truth.x_m);
    const double gx = std::round((a[i].truth.x_m - 0.4) / 0.2) * 0.2 + 0.4;
    off_grid += std::abs(a[i].truth.x_m - gx) > 0.01;
  }
  EXPECT_GT(off_grid, 80);
  EXPECT_NE(a[0].truth.x_m, c[0].truth.x_m);
}

TEST(CasePlan, SelectionKeepsTheIndexSoStreamsDoNotShift) {
  CasePlanOptions o;
  o.only = {"x100_y190_S", "x040_y070_R"};
  const auto cases = plan_cases(Variant::kPaper, o, 1);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].id, "x040_y070_R");
  EXPECT_EQ(cases[0].index, 2u);
  // Each selected case keeps its place in the full plan (the index its streams are drawn
  // with). Locations run x-major: x = 1.0 m is the 4th of 7 columns, y = 1.9 m the 4th of 6
  // rows, so x100_y190 is location 3 * 6 + 3 = 21, and S the 2nd of L, S, R: 3 * 21 + 1 = 64.
  const auto full = plan_cases(Variant::kPaper, {}, 1);
  EXPECT_EQ(cases[1].id, "x100_y190_S");
  EXPECT_EQ(cases[1].index, 64u);
  for (const auto& c : cases) {
    ASSERT_LT(c.index, full.size());
    EXPECT_EQ(full[c.index].id, c.id);
    EXPECT_EQ(full[c.index].truth.x_m, c.truth.x_m);
    EXPECT_EQ(full[c.index].truth.y_m, c.truth.y_m);
    EXPECT_EQ(full[c.index].truth.heading_rad, c.truth.heading_rad);
  }
  o.only.clear();
  o.limit = 5;
  const auto first5 = plan_cases(Variant::kPaper, o, 1);
  ASSERT_EQ(first5.size(), 5u);
  for (std::size_t i = 0; i < first5.size(); ++i) {
    EXPECT_EQ(first5[i].index, i);
    EXPECT_EQ(first5[i].id, full[i].id);
  }
}

TEST(CasePlan, ValidateListsEveryProblem) {
  CasePlanOptions o;
  o.grid_x_m.clear();
  o.turn_heading_deg = 120;
  o.offgrid_count = 0;
  o.grid_y_m = {0.2};
  EXPECT_EQ(o.validate().size(), 4u);
}

}  // namespace
}  // namespace trifuse::sim
