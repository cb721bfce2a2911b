// The benchmark harness: runs an ExperimentConfig: resolves its datasets, splits each by its
// protocol, fits every estimator on the training split, runs the test split on every core (one
// estimator instance per worker; no estimator is assumed thread-safe), and computes the metrics
// of every estimator x protocol x condition.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "trifuse/eval/experiment_config.hpp"
#include "trifuse/eval/metrics.hpp"
#include "trifuse/eval/prediction.hpp"

namespace trifuse::eval {

struct BenchOptions {
  int threads = 0;         ///< > 0 overrides the config's `threads`
  std::string cache_dir;   ///< non-empty overrides the config's `cache_dir`
  bool refresh = false;    ///< simulate cached datasets anew
  /// Non-empty: test only these cases (ids) of each protocol's test split. A case that no
  /// protocol tests is a ConfigError, raised before any fit (trifuse estimate --case).
  std::vector<std::string> only_cases;
};

/// Reports a long stage: begin(label, total units), tick(n), end().
struct BenchProgress {
  std::function<void(const std::string&, std::size_t)> begin;
  std::function<void(std::size_t)> tick;
  std::function<void()> end;
};

/// How one estimator was fitted for one protocol.
struct FitRecord {
  std::string estimator, type, protocol;
  std::size_t train_observations = 0;
  double fit_s = 0.0;
  bool cloned = true;  ///< false: each worker was built and fitted anew (no clone())
};

struct BenchResult {
  std::vector<Prediction> predictions;  ///< protocol, estimator, case and frame order
  std::vector<ResultRow> results;       ///< protocol, estimator, condition order
  std::vector<FitRecord> fits;
  std::map<std::string, std::string> dataset_dirs;  ///< experiment dataset name -> directory
  int threads = 1;
  double wall_s = 0.0;
  long recalled_estimates = 0;  ///< pipeline members' estimates recalled, not recomputed (EstimateMemo)
};

/// Runs the whole experiment. Throws ConfigError or DataError (naming file and key) when the
/// config, an estimator's options or a dataset is bad, before any long work where it can.
BenchResult run_bench(const ExperimentConfig& config, const BenchOptions& options = {},
                      const BenchProgress& progress = {});

/// Draws figures into `<staging>/figures/` from the run's files in `staging`; returns the file
/// names it wrote (report.md links them).
using FigureMaker = std::function<std::vector<std::string>(const std::string& staging_dir)>;

/// A FigureMaker that runs `script` (scripts/bench_figures.py) with Debian's python3 (which sees
/// python3-matplotlib) on the staging directory and takes the PNG names it prints. A failing
/// script costs the figures (with a warning), not the run.
FigureMaker script_figure_maker(const std::string& script);

/// Writes metrics.json, predictions.csv, run.yaml, the figures (when `figures` is given) and
/// report.md into `dir`, replacing an earlier run only once every file is complete (a staging
/// directory beside it is swapped in).
void write_bench_outputs(const std::string& dir, const ExperimentConfig& config, const BenchResult& result,
                         const FigureMaker& figures = {});

/// The comparison table printed at the end of a run: one block per protocol, one line per
/// estimator, on the conditions `all`, `near` and `far` where they were computed.
std::string comparison_table(const BenchResult& result);

}  // namespace trifuse::eval
