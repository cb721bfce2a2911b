// Latency of acoustic_trilateration's estimate() (goal <= 50 us) on synthetic pings: a leader
// heard by three beams (the end wall by the fourth), near and far, with the default heading
// hypotheses and with one.
#include <benchmark/benchmark.h>

#include <cmath>

#include "trifuse/geometry/acoustic_trilateration.hpp"

namespace {

using trifuse::Observation;
using trifuse::RangeReadings;
using trifuse::SensorRig;
using trifuse::geometry::AcousticTrilateration;
using trifuse::geometry::AcousticTrilaterationOptions;

// Ranges of a flat tail at (x, y) (head depth) for the rangers whose cone holds it, else the end wall.
Observation pings(const SensorRig& rig, double x, double y) {
  const Eigen::Isometry3d T = rig.T_world_head_iso();
  Observation obs;
  RangeReadings r;
  r.range_m.resize(static_cast<Eigen::Index>(rig.rangers.size()));
  r.age_s = Eigen::VectorXd::Zero(r.range_m.size());
  for (std::size_t i = 0; i < rig.rangers.size(); ++i) {
    const Eigen::Vector3d s = T * rig.rangers[i].position_head_m, a = T.linear() * rig.rangers[i].axis_head();
    const Eigen::Vector3d q(std::clamp(s.x(), x - 0.055, x + 0.055), y, T.translation().z());
    const bool in = std::acos((q - s).normalized().dot(a)) * 180 / M_PI < rig.rangers[i].half_angle_deg - 1;
    r.range_m[static_cast<Eigen::Index>(i)] = in ? (q - s).norm() + 0.002 * ((i % 2) ? 1 : -1) : 4.0 - s.y();
  }
  obs.ranges = r;
  return obs;
}

void run(benchmark::State& state, AcousticTrilaterationOptions options, double x, double y) {
  const SensorRig rig = SensorRig::paper_default();
  AcousticTrilateration est("acoustic", rig, std::move(options));
  const Observation obs = pings(rig, x, y);
  int valid = 0;
  for (auto _ : state) {
    const auto e = est.estimate(obs);
    valid += e.valid;
    benchmark::DoNotOptimize(e);
  }
  state.counters["valid"] = benchmark::Counter(valid, benchmark::Counter::kAvgIterations);
}

void BM_EstimateNear(benchmark::State& s) { run(s, {}, 1.05, 1.0); }
void BM_EstimateFar(benchmark::State& s) { run(s, {}, 1.1, 2.9); }
void BM_EstimateFarOneHeading(benchmark::State& s) {
  AcousticTrilaterationOptions o;
  o.heading_hypotheses_deg = {0.0};
  run(s, o, 1.1, 2.9);
}

// Cheaper sweeps far away: (starts per heading, seed step in degrees).
void BM_EstimateFarCheap(benchmark::State& s) {
  AcousticTrilaterationOptions o;
  o.starts = static_cast<int>(s.range(0));
  o.seed_step_deg = static_cast<double>(s.range(1));
  run(s, o, 1.1, 2.9);
}

}  // namespace

BENCHMARK(BM_EstimateNear)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateFar)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateFarOneHeading)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateFarCheap)->Args({1, 1})->Args({3, 3})->Args({1, 3})->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
