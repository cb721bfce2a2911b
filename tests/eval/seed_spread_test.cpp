// Seed spread: the report's summary of one estimator over its seeds, and the verdict on each
// expected ordering, judged against that spread (a difference smaller than it is a tie).
#include "trifuse/eval/seed_spread.hpp"

#include <gtest/gtest.h>

namespace trifuse::eval {
namespace {

ResultRow row(const std::string& estimator, double rmse_m, const std::string& condition = "near") {
  ResultRow r;
  r.estimator = estimator;
  r.protocol = "paper";
  r.condition = condition;
  r.position_rmse_m = rmse_m;
  r.direction_accuracy = 0.9;
  return r;
}

// The line of `markdown` that starts with "- <a> <= <b>:", or "" when there is none.
std::string verdict_line(const std::string& markdown, const std::string& a, const std::string& b) {
  const std::string head = "- " + a + " <= " + b + ":";
  const auto at = markdown.find(head);
  if (at == std::string::npos) return "";
  return markdown.substr(at, markdown.find('\n', at) - at);
}

TEST(SeedSpread, TheSeedSuffixIsStrippedAndNothingElse) {
  EXPECT_EQ(seed_group("optical_net_s2"), "optical_net");
  EXPECT_EQ(seed_group("trimodal_net_s12"), "trimodal_net");
  EXPECT_EQ(seed_group("fused_s"), "fused_s");
  EXPECT_EQ(seed_group("net_s1_extra"), "net_s1_extra");
}

TEST(SeedSpread, EachOrderingIsJudgedAgainstTheSpreadOfItsTwoSides) {
  BenchResult r;
  // a: 0.10 +- 0.01, b: 0.20 +- 0.01 (clearly worse), c: 0.205 +- 0.01 (a tie with b),
  // d: 0.05 +- 0.01 (clearly better than c).
  for (const auto& [name, values] : std::vector<std::pair<std::string, std::vector<double>>>{
           {"a", {0.09, 0.10, 0.11}}, {"b", {0.19, 0.20, 0.21}}, {"c", {0.195, 0.205, 0.215}}, {"d", {0.04, 0.05, 0.06}}})
    for (std::size_t s = 0; s < values.size(); ++s) r.results.push_back(row(name + "_s" + std::to_string(s + 1), values[s]));
  r.results.push_back(row("a_s1", 9.0, "far"));  // another condition: not counted
  ReportOptions o;
  o.orderings = {{"a", "b", "c"}, {"c", "d"}, {"a", "missing"}};
  const std::string md = seed_spread_markdown(r, o);

  EXPECT_NE(md.find("| a | 3 | 0.1000 +- 0.0100 | 0.0900 .. 0.1100 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | 3 | 0.2000 +- 0.0100 |"), std::string::npos) << md;
  const std::string ab = verdict_line(md, "a", "b");
  EXPECT_EQ(ab.find(": holds ("), ab.find(':')) << ab;
  EXPECT_NE(ab.find("(0.1000 vs 0.2000 m, seed spread 0.0141 m)"), std::string::npos) << ab;
  EXPECT_NE(verdict_line(md, "b", "c").find("holds, but within the seed spread"), std::string::npos) << md;
  const std::string cd = verdict_line(md, "c", "d");
  EXPECT_NE(cd.find(": reversed ("), std::string::npos) << cd;
  EXPECT_EQ(cd.find("tie"), std::string::npos) << cd;
  EXPECT_NE(verdict_line(md, "a", "missing").find("n/a (no result)"), std::string::npos) << md;
}

TEST(SeedSpread, AReversalSmallerThanTheSpreadIsATie) {
  BenchResult r;
  for (double v : {0.20, 0.22}) r.results.push_back(row("x_s" + std::to_string(r.results.size() + 1), v));
  for (double v : {0.19, 0.21}) r.results.push_back(row("y_s" + std::to_string(r.results.size() + 1), v));
  ReportOptions o;
  o.orderings = {{"x", "y"}};
  const std::string line = verdict_line(seed_spread_markdown(r, o), "x", "y");
  EXPECT_NE(line.find("reversed within the seed spread (a tie)"), std::string::npos) << line;
}

TEST(SeedSpread, NothingToSayWithOneSeedEachAndNoOrderings) {
  BenchResult r;
  r.results = {row("a", 0.1), row("b", 0.2)};
  EXPECT_EQ(seed_spread_markdown(r, ReportOptions{}), "");
  ReportOptions o;
  o.orderings = {{"a", "b"}};
  const std::string md = seed_spread_markdown(r, o);
  EXPECT_NE(verdict_line(md, "a", "b").find("holds ("), std::string::npos) << md;
  EXPECT_NE(verdict_line(md, "a", "b").find("seed spread 0.0000 m"), std::string::npos) << md;
}

}  // namespace
}  // namespace trifuse::eval
