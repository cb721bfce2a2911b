// Posterior weights from costs and the temperature that makes them honest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "trifuse/core/softmax_temperature.hpp"
#include "trifuse/core/splitmix.hpp"

namespace trifuse {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double uniform(std::uint64_t& state) {
  state = splitmix64(state);
  return static_cast<double>(state >> 11) * 0x1.0p-53;
}

TEST(SoftmaxOfCosts, WeighsByTheCostDifferencesOverTheTemperatureAndDropsUnfittedHypotheses) {
  const auto p = softmax_of_costs({10.0, 10.0 + std::log(2.0), kInf}, 1.0);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(p[1], 1.0 / 3.0, 1e-12);
  EXPECT_EQ(p[2], 0.0);
  // Twice the temperature halves the difference: weights 1 and 1 / sqrt(2).
  const auto q = softmax_of_costs({10.0, 10.0 + std::log(2.0), std::nan("")}, 2.0);
  EXPECT_NEAR(q[0] / q[1], std::sqrt(2.0), 1e-12);
  EXPECT_EQ(q[2], 0.0);
  // Huge costs do not overflow (the minimum is taken out first); none finite gives all zeros.
  const auto r = softmax_of_costs({1e300, 1e300}, 1.0);
  EXPECT_NEAR(r[0], 0.5, 1e-12);
  for (double v : softmax_of_costs({kInf, kInf}, 1.0)) EXPECT_EQ(v, 0.0);
}

// Decisions whose truth is drawn from the softmax of their costs at a known temperature.
std::vector<ScoredDecision> drawn_at(double temperature, int n, std::uint64_t seed) {
  std::vector<ScoredDecision> out;
  std::uint64_t state = seed;
  for (int i = 0; i < n; ++i) {
    ScoredDecision d;
    for (int h = 0; h < 3; ++h) d.costs.push_back(12.0 * uniform(state));
    const auto p = softmax_of_costs(d.costs, temperature);
    const double u = uniform(state);
    d.truth = u < p[0] ? 0 : u < p[0] + p[1] ? 1 : 2;
    out.push_back(d);
  }
  return out;
}

TEST(FitSoftmaxTemperature, RecoversTheTemperatureTheTruthsWereDrawnAt) {
  for (double t : {0.5, 2.0, 5.0}) {
    const double fitted = fit_softmax_temperature(drawn_at(t, 4000, 7), 1.0);
    EXPECT_NEAR(std::log(fitted), std::log(t), 0.15) << "drawn at " << t << ", fitted " << fitted;
  }
}

TEST(FitSoftmaxTemperature, KeepsTheFallbackWithTooFewDecisionsAndIgnoresUnfittedTruths) {
  auto few = drawn_at(2.0, 9, 3);
  EXPECT_EQ(fit_softmax_temperature(few, 1.25), 1.25);
  // A decision whose true hypothesis was not fitted says nothing about the temperature.
  auto with_unfitted = drawn_at(2.0, 400, 5);
  const double base = fit_softmax_temperature(with_unfitted, 1.0);
  for (int i = 0; i < 50; ++i) with_unfitted.push_back(ScoredDecision{{1.0, kInf, 3.0}, 1});
  with_unfitted.push_back(ScoredDecision{{1.0, 2.0}, 5});  // an index out of range
  EXPECT_EQ(fit_softmax_temperature(with_unfitted, 1.0), base);
  // Nor does one with a single finite cost: P(truth) = 1 at every temperature. An estimator with
  // one hypothesis keeps its fallback instead of the search's lower bound.
  auto with_single = drawn_at(2.0, 400, 5);
  for (int i = 0; i < 50; ++i) with_single.push_back(ScoredDecision{{kInf, 4.0, kInf}, 1});
  EXPECT_EQ(fit_softmax_temperature(with_single, 1.0), base);
  std::vector<ScoredDecision> single(40, ScoredDecision{{3.0}, 0});
  EXPECT_EQ(fit_softmax_temperature(single, 1.75), 1.75);
  // The search's bounds hold: decisions that always pick the cheapest want T -> 0.
  std::vector<ScoredDecision> sure;
  for (int i = 0; i < 20; ++i) sure.push_back(ScoredDecision{{0.0, 1.0, 2.0}, 0});
  TemperatureSearch search;
  search.min_temperature = 0.25;
  EXPECT_NEAR(fit_softmax_temperature(sure, 1.0, search), 0.25, 1e-12);
}

}  // namespace
}  // namespace trifuse
