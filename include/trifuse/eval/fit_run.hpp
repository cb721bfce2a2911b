// trifuse fit: fits one estimator of an experiment on one protocol's training split, exactly as
// trifuse bench would, and saves it as an estimator config (Estimator::fitted_config) that
// vehicle software, `trifuse estimate` or another experiment loads with `{file: DIR/estimator.yaml}`
// instead of fitting again. Before the directory is put in place, the saved estimator is built
// from it and must answer exactly as the fitted one on a sample of the test split.
#pragma once

#include <cstddef>
#include <string>

#include "trifuse/core/estimate.hpp"
#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/experiment_config.hpp"

namespace trifuse::eval {

struct FitRequest {
  std::string estimator;    ///< its name in the experiment ("": the first)
  std::string protocol;     ///< a protocol's result name, e.g. "paper_random" ("": the first)
  std::string out_dir;      ///< estimator.yaml and the files it names (a network's weights) go here
  std::size_t verify = 20;  ///< test observations the saved estimator must answer as the fitted one (0: none)
  /// Fit on every frame of the protocol's dataset (for deployment: nothing is held out; the
  /// saved estimator is then checked on training frames).
  bool all_frames = false;
  int threads = 0;          ///< for simulating a missing dataset (0: every core)
};

struct FitRunResult {
  std::string estimator, config;  ///< config: the saved estimator.yaml
  std::string protocol;           ///< what it was fitted on: "paper training split", "every frame"
  std::size_t train_observations = 0;
  std::size_t verified = 0;  ///< test observations answered identically
  double seconds = 0.0;
};

/// Fits, saves and verifies as above. Throws ConfigError naming the experiment when the
/// estimator or protocol is not in it or the estimator cannot be saved, and Error when the saved
/// estimator answers differently (the out directory is then left as it was).
FitRunResult run_fit(const ExperimentConfig& cfg, const FitRequest& request, const BenchProgress& progress);

/// "" when `a` and `b` are the same answer (validity, reason code, position, covariance, heading,
/// direction probabilities and d, bit for bit, NaN equal to NaN; timings and the reason's words
/// aside), else the first difference in words.
std::string estimate_difference(const Estimate& a, const Estimate& b);

}  // namespace trifuse::eval
