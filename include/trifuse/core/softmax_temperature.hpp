// Posterior weights of competing hypotheses from their costs, and the temperature that makes
// them honest: the estimators that score L / S / R (or heading) hypotheses by a negative
// log-likelihood calibrate how much to trust its differences on labelled training data.
#pragma once

#include <vector>

namespace trifuse {

/// P_h proportional to exp(-(C_h - C_min) / temperature) over the finite costs; a hypothesis
/// that could not be fitted (a cost that is not finite) gets 0. All zeros when none is finite.
std::vector<double> softmax_of_costs(const std::vector<double>& costs, double temperature);

/// One labelled decision: each hypothesis' cost (negative log-likelihood; not finite for one
/// that could not be fitted) and the index of the true one.
struct ScoredDecision {
  std::vector<double> costs;
  int truth = 0;
};

/// The search of fit_softmax_temperature().
struct TemperatureSearch {
  double min_temperature = 0.05;
  double max_temperature = 200.0;
  double log_step = 0.05;       ///< grid step in log(temperature)
  int min_decisions = 10;       ///< fewer decisions than this: keep the fallback
  double probability_floor = 1e-9;  ///< added to P(truth) before its log (a sure mistake costs ~21, not inf)
};

/// The temperature on the log grid that maximizes sum log(P_T(truth) + floor) over `decisions`
/// (the first of equals); `fallback` when there are fewer than min_decisions of them. Decisions
/// whose true hypothesis has no finite cost take no part, nor do those with a single finite
/// cost (one hypothesis, or the others not fitted), whose P(truth) is 1 at every temperature.
double fit_softmax_temperature(const std::vector<ScoredDecision>& decisions, double fallback,
                               const TemperatureSearch& search = {});

}  // namespace trifuse
