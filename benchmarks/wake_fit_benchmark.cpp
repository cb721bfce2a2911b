// Latency of wake_fit's estimate(): a strong straight-ahead wake (detection plus three Ceres
// hypothesis fits), a one-sided wake, and still water (the detection test alone), and the two
// wakes again under a calibrated location-mixture prior (a fit per component). Goal: <= 2 ms.
//   build/bin/wake_fit_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "trifuse/geometry/wake_fit.hpp"

namespace {

using trifuse::geometry::WakeFitEstimator;
using trifuse::geometry::WakeFitOptions;

// A window of `ports` x 64 samples: Gaussian loads centred on columns (the jets), a
// deterministic pseudo-noise of a few Pa.
trifuse::Observation window(double left_pa, double right_pa, double centre_pa) {
  trifuse::Observation obs;
  Eigen::MatrixXd p(9, 64);
  unsigned s = 12345;
  for (int k = 0; k < 9; ++k) {
    const int col = k % 3, row = k / 3;
    const double load = (col == 0 ? left_pa : col == 2 ? right_pa : centre_pa) * (row == 1 ? 1.0 : 0.5);
    for (int c = 0; c < 64; ++c) {
      s = s * 1103515245u + 12345u;
      const double u = static_cast<double>((s >> 8) & 0xffff) / 65536.0 - 0.5;
      p(k, c) = load * (1.0 + 0.6 * u) + 9.0 * u;
    }
  }
  obs.pressure = trifuse::PressureWindow{p, 0.5, 31.5};
  return obs;
}

// The mixture prior a fit() on the quick profile's paper split calibrates: a component per
// training location whose wake was detected (4 L, 5 S, 4 R), plus each action's broad prior.
WakeFitOptions with_location_priors() {
  WakeFitOptions o;
  const std::vector<std::pair<int, std::array<double, 2>>> at = {
      {0, {0.4, 0.9}}, {0, {0.6, 0.7}}, {0, {0.6, 0.9}}, {0, {0.8, 0.7}}, {1, {1.0, 0.7}},
      {1, {1.0, 0.9}}, {1, {1.0, 1.7}}, {1, {1.0, 1.9}}, {1, {0.8, 1.7}}, {2, {1.2, 0.7}},
      {2, {1.4, 0.7}}, {2, {1.4, 0.9}}, {2, {1.6, 0.9}}};
  for (const auto& [direction, xy] : at) {
    trifuse::geometry::WakeLocationPrior lp;
    lp.direction = direction;
    lp.position.mean_m = xy;
    lp.position.sd_m = {o.location_prior_floor_m, o.location_prior_floor_m};
    lp.weight = direction == 1 ? 0.2 : 0.25;
    o.location_priors.push_back(lp);
  }
  return o;
}

void run(benchmark::State& state, const trifuse::Observation& obs, WakeFitOptions options = {}) {
  WakeFitEstimator est("wake_fit", std::move(options), trifuse::SensorRig::paper_default());
  int valid = 0;
  for (auto _ : state) {
    const auto e = est.estimate(obs);
    valid += e.valid;
    benchmark::DoNotOptimize(e);
  }
  state.counters["valid"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}

void BM_WakeFitStraightWake(benchmark::State& state) { run(state, window(70.0, 70.0, 30.0)); }
void BM_WakeFitOneSidedWake(benchmark::State& state) { run(state, window(2.0, 6.0, 11.0)); }
void BM_WakeFitStillWater(benchmark::State& state) { run(state, window(0.0, 0.0, 0.0)); }
void BM_WakeFitStraightWakeLocationPriors(benchmark::State& state) {
  run(state, window(70.0, 70.0, 30.0), with_location_priors());
}
void BM_WakeFitOneSidedWakeLocationPriors(benchmark::State& state) {
  run(state, window(2.0, 6.0, 11.0), with_location_priors());
}

BENCHMARK(BM_WakeFitStraightWake)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WakeFitOneSidedWake)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WakeFitStillWater)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WakeFitStraightWakeLocationPriors)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WakeFitOneSidedWakeLocationPriors)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
