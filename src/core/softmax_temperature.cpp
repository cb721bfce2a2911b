#include "trifuse/core/softmax_temperature.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace trifuse {

std::vector<double> softmax_of_costs(const std::vector<double>& costs, double temperature) {
  double cmin = std::numeric_limits<double>::infinity();
  for (double c : costs)
    if (std::isfinite(c)) cmin = std::min(cmin, c);
  std::vector<double> p(costs.size(), 0.0);
  double sum = 0.0;
  for (std::size_t h = 0; h < costs.size(); ++h) {
    if (!std::isfinite(costs[h])) continue;
    p[h] = std::exp(-(costs[h] - cmin) / temperature);
    sum += p[h];
  }
  if (sum > 0)
    for (double& v : p) v /= sum;
  return p;
}

double fit_softmax_temperature(const std::vector<ScoredDecision>& decisions, double fallback,
                               const TemperatureSearch& search) {
  std::vector<const ScoredDecision*> usable;
  for (const auto& d : decisions) {
    if (d.truth < 0 || static_cast<std::size_t>(d.truth) >= d.costs.size() ||
        !std::isfinite(d.costs[static_cast<std::size_t>(d.truth)]))
      continue;
    // With one finite cost P(truth) is 1 at every temperature: the decision says nothing about it.
    const auto finite = std::count_if(d.costs.begin(), d.costs.end(), [](double c) { return std::isfinite(c); });
    if (finite >= 2) usable.push_back(&d);
  }
  if (static_cast<int>(usable.size()) < search.min_decisions) return fallback;
  double best_t = fallback, best_ll = -std::numeric_limits<double>::infinity();
  const double hi = std::log(search.max_temperature) + 1e-12;
  for (double lt = std::log(search.min_temperature); lt <= hi; lt += search.log_step) {
    const double t = std::exp(lt);
    double ll = 0.0;
    for (const ScoredDecision* d : usable)
      ll += std::log(softmax_of_costs(d->costs, t)[static_cast<std::size_t>(d->truth)] + search.probability_floor);
    if (ll > best_ll) best_ll = ll, best_t = t;
  }
  return best_t;
}

}  // namespace trifuse
