// Cost of the simulator's parts: one stereo pair (after the per-case caches are built), one
// ranger ping, one sample of the nine pressure ports. The quick profile's 2-minute budget is
// about 126 cases x (40 pairs + ~1700 pings + ~730 samples) over 2 cores.
//
//   build/bin/sim_models_benchmark
#include <benchmark/benchmark.h>

#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/sim/camera_model.hpp"
#include "trifuse/sim/pressure_array_model.hpp"
#include "trifuse/sim/propulsion.hpp"
#include "trifuse/sim/ranger_model.hpp"
#include "trifuse/sim/scene.hpp"

namespace {

using namespace trifuse;
using namespace trifuse::sim;

Scene scene_at(double y) {
  TargetPose pose;
  pose.y_m = y;
  return Scene(PoolGeometry{}, TargetGeometry{}, pose);
}

void BM_StereoPair(benchmark::State& state) {
  const SensorRig rig = SensorRig::paper_default();
  CameraSimOptions opt;
  opt.width_px = static_cast<int>(state.range(0));
  opt.height_px = opt.width_px * 3 / 4;
  const Scene scene = scene_at(static_cast<double>(state.range(1)) / 10.0);
  StereoCameraModel model(opt, Water::pool(), rig.camera, 1);
  Rng rng(1);
  const auto thrusters = Propulsion{}.thrusters(Direction::kStraight);
  double t = 30.0;
  model.render(scene, rig.T_world_head_iso(), t, thrusters, rng);  // builds the per-case caches
  for (auto _ : state) {
    t += 0.25;
    benchmark::DoNotOptimize(model.render(scene, rig.T_world_head_iso(), t, thrusters, rng));
  }
}
BENCHMARK(BM_StereoPair)->ArgNames({"width", "y_dm"})->Args({320, 9})->Args({320, 29})->Args({640, 9})->Args({640, 29})
    ->Unit(benchmark::kMillisecond);

void BM_RangerPing(benchmark::State& state) {
  const SensorRig rig = SensorRig::paper_default();
  RangerModel model(AcousticSimOptions{}, Water::pool(), rig.rangers);
  const Scene scene = scene_at(static_cast<double>(state.range(0)) / 10.0);
  Rng rng(2);
  double t = 30.0;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.ping(scene, rig.T_world_head_iso(), i, t, rng));
    i = (i + 1) % 4;
    t += 0.025;
  }
}
BENCHMARK(BM_RangerPing)->ArgName("y_dm")->Arg(7)->Arg(19)->Arg(31)->Unit(benchmark::kMicrosecond);

void BM_PressureSample(benchmark::State& state) {
  const SensorRig rig = SensorRig::paper_default();
  Rng rng(3);
  PressureArrayModel model(PressureSimOptions{}, WakeOptions{}, Water::pool(), rig, rng);
  const Scene scene = scene_at(0.9);
  const auto thrusters = Propulsion{}.thrusters(Direction::kStraight);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.sample(scene, rig.T_world_head_iso(), thrusters, t, rng));
    t += 0.1;
  }
}
BENCHMARK(BM_PressureSample)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
