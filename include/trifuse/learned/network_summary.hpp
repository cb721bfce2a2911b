// What a network configuration costs: parameters and multiply-accumulates per module in both of
// NETWORK.md's conventions, counted while the real forward pass runs (batch 1), and the median
// batch-1 inference latency. Behind `trifuse info --model` and the learned network benchmark.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "trifuse/learned/network_config.hpp"

namespace trifuse::learned {

/// Cost of one module (a dotted path such as "oafem" or "pfem.bilstm"), its children included.
struct ModuleCost {
  std::string module;
  std::int64_t params = 0;               ///< trainable parameters
  std::int64_t macs = 0;                 ///< conv, linear and LSTM gate multiply-adds
  std::int64_t flops_ptflops_style = 0;  ///< macs + bias, BN, ReLU, pooling, LSTM elementwise terms
};

/// Costs of a configuration at its input size.
struct NetworkSummary {
  int input_px = 0;
  std::vector<ModuleCost> modules;     ///< top-level modules, in forward order
  std::vector<ModuleCost> submodules;  ///< their children ("oafem.stage1", "pfem.bilstm"), in order
  ModuleCost total;                    ///< module "total"
};

/// Builds the network of `cfg` (input size cfg.input.size_px), runs one batch-1 forward pass in
/// eval mode and counts. Throws ConfigError for an invalid configuration.
NetworkSummary summarize_network(const NetworkConfig& cfg);

/// A randomly initialised network in eval mode with a fixed random batch-1 input: the unit of
/// inference latency.
class LatencyProbe {
 public:
  /// `threads` > 0 sets LibTorch's intra-op thread count (process-wide).
  LatencyProbe(const NetworkConfig& cfg, int threads);
  ~LatencyProbe();
  LatencyProbe(const LatencyProbe&) = delete;
  LatencyProbe& operator=(const LatencyProbe&) = delete;
  /// One forward pass under an inference guard.
  void run_once();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One training step (forward, smooth-L1 loss, backward, SGD step) on a random batch, repeated
/// for the training-throughput benchmark.
class TrainingStepProbe {
 public:
  /// `threads` > 0 sets LibTorch's intra-op thread count (process-wide).
  TrainingStepProbe(const NetworkConfig& cfg, int batch, int threads);
  ~TrainingStepProbe();
  TrainingStepProbe(const TrainingStepProbe&) = delete;
  TrainingStepProbe& operator=(const TrainingStepProbe&) = delete;
  void run_step();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Median and spread of batch-1 inference times.
struct LatencyStats {
  double median_ms = 0, min_ms = 0, max_ms = 0;
  int runs = 0, threads = 0;
};

/// Times `runs` forward passes (after `warmup` untimed ones) of a LatencyProbe.
LatencyStats measure_latency(const NetworkConfig& cfg, int threads, int runs = 50, int warmup = 5);

}  // namespace trifuse::learned
