// Simulation throughput: the quick profile end to end (126 cases, 40 frames, 320x240, written
// as JPEG), and the paper-scale profile (800 frames a case at 640x480) extrapolated from a
// measured part: a few cases at full length, whose per-case time times 126 is the estimate.
//
//   build/bin/simulate_benchmark --benchmark_counters_tabular=true
#include <chrono>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "trifuse/core/config.hpp"
#include "trifuse/eval/simulated_dataset.hpp"
#include "trifuse/sim/simulator.hpp"

namespace {

namespace fs = std::filesystem;
using trifuse::sim::SimConfig;
using trifuse::sim::Simulator;

double simulate_to_disk(const SimConfig& config, const fs::path& dir) {
  fs::remove_all(dir);
  const Simulator sim(config);
  const auto start = std::chrono::steady_clock::now();
  trifuse::eval::simulate_dataset(sim, dir.string());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fs::remove_all(dir);
  return s;
}

void BM_QuickProfile(benchmark::State& state) {
  const SimConfig config = SimConfig::load(std::string(TRIFUSE_SOURCE_DIR) + "/configs/sim/quick.yaml");
  const fs::path dir = fs::temp_directory_path() / "trifuse_bench_quick";
  for (auto _ : state) {
    const double s = simulate_to_disk(config, dir);
    state.SetIterationTime(s);
    state.counters["cases"] = 126;
    state.counters["seconds"] = s;
    state.counters["budget_s"] = 120;
  }
}
BENCHMARK(BM_QuickProfile)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

void BM_PaperProfileExtrapolated(benchmark::State& state) {
  const int measured_cases = static_cast<int>(state.range(0));
  SimConfig config = SimConfig::load(std::string(TRIFUSE_SOURCE_DIR) + "/configs/sim/paper.yaml");
  // Measure a spread of cases (near, mid, far) at full paper length.
  config.cases.only = {"x100_y070_S", "x060_y190_L", "x140_y310_R", "x040_y090_S"};
  config.cases.only.resize(static_cast<std::size_t>(measured_cases));
  const fs::path dir = fs::temp_directory_path() / "trifuse_bench_paper";
  for (auto _ : state) {
    const double s = simulate_to_disk(config, dir);
    state.SetIterationTime(s);
    const double per_case = s / measured_cases;
    state.counters["measured_cases"] = measured_cases;
    state.counters["s_per_case"] = per_case;
    // Cases are independent and run in parallel over the cores, as in the measured part.
    state.counters["extrapolated_126_cases_s"] = per_case * 126;
  }
}
BENCHMARK(BM_PaperProfileExtrapolated)->Arg(2)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
