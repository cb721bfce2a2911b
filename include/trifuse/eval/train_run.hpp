// trifuse train: fits one estimator of an experiment on one protocol's training split, exactly
// as trifuse bench would, with its checkpoints in a directory of the user's choosing, so that a
// long training can be watched, interrupted (SIGINT or SIGKILL) and resumed.
#pragma once

#include <functional>
#include <string>

#include "trifuse/core/estimator.hpp"
#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/experiment_config.hpp"

namespace trifuse::eval {

struct TrainRequest {
  std::string estimator;  ///< its name in the experiment ("": the first of type learned_net)
  std::string protocol;   ///< a protocol's result name, e.g. "paper_random" ("": the first)
  std::string out_dir;    ///< checkpoint.pt goes here, rewritten after every epoch
  bool resume = false;    ///< continue from out_dir/checkpoint.pt
  int threads = 0;        ///< for simulating a missing dataset (0: every core)
};

struct TrainRunResult {
  std::string estimator, protocol, checkpoint;
  std::size_t train_observations = 0;
  double seconds = 0.0;
};

/// Builds the estimator with checkpoint_dir = out_dir (and resume), then fits it on the training
/// split of the protocol. `prepare` sees the estimator before fit() (e.g. to attach a progress
/// display). Throws ConfigError naming the experiment file when the estimator or the protocol is
/// not in it, or the estimator is not a learned_net.
TrainRunResult run_training(const ExperimentConfig& cfg, const TrainRequest& request, const BenchProgress& progress,
                            const std::function<void(Estimator&)>& prepare = {});

}  // namespace trifuse::eval
