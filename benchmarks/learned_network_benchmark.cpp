// Batch-1 inference latency of the paper's tri-modal network (configs/models/trimodal.yaml) at the
// CPU default input (112) and the paper's (224), and training throughput (samples per second of
// SGD steps on batches of 64), one LibTorch thread and two:
//   build/bin/learned_network_benchmark --benchmark_counters_tabular=true
// NETWORK.md's peer timings (PyTorch eager, one thread, this machine): 5.8 ms at 112, 10.2 ms at 224.
#include <string>

#include <benchmark/benchmark.h>

#include "trifuse/learned/network_config.hpp"
#include "trifuse/learned/network_summary.hpp"

namespace {

void BM_TrimodalInference(benchmark::State& state) {
  trifuse::learned::NetworkConfig cfg =
      trifuse::learned::NetworkConfig::load(std::string(TRIFUSE_SOURCE_DIR) + "/configs/models/trimodal.yaml");
  cfg.input.size_px = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  trifuse::learned::LatencyProbe probe(cfg, threads);
  for (int i = 0; i < 3; ++i) probe.run_once();  // warm-up: allocator and kernel selection
  for (auto _ : state) probe.run_once();
  state.counters["input_px"] = static_cast<double>(cfg.input.size_px);
  state.counters["threads"] = threads;
}
BENCHMARK(BM_TrimodalInference)
    ->ArgNames({"input", "threads"})
    ->Args({112, 1})
    ->Args({224, 1})
    ->Args({112, 2})
    ->Args({224, 2})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->UseRealTime();

// Training throughput: one SGD step on a batch of 64, reported as samples per second.
void BM_TrimodalTrainingStep(benchmark::State& state) {
  trifuse::learned::NetworkConfig cfg =
      trifuse::learned::NetworkConfig::load(std::string(TRIFUSE_SOURCE_DIR) + "/configs/models/trimodal.yaml");
  cfg.input.size_px = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  constexpr int kBatch = 64;
  trifuse::learned::TrainingStepProbe probe(cfg, kBatch, threads);
  probe.run_step();  // warm-up
  for (auto _ : state) probe.run_step();
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(kBatch) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["input_px"] = static_cast<double>(cfg.input.size_px);
  state.counters["threads"] = threads;
}
BENCHMARK(BM_TrimodalTrainingStep)
    ->ArgNames({"input", "threads"})
    ->Args({112, 1})
    ->Args({224, 1})
    ->Args({112, 2})
    ->Args({224, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
