// trifuse estimate: runs one estimator of an experiment, fitted on one protocol's training split
// exactly as trifuse bench fits it (trained networks come from the fit cache), over that
// protocol's test split, and prints every estimate beside the truth: the per-observation view
// that bench's summary hides.
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "trifuse/core/atomic_file.hpp"
#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/experiment_config.hpp"

namespace trifuse::cli {

namespace {

struct EstimateArgs {
  std::string config, estimator, protocol, csv, cache;
  std::vector<std::string> cases, overrides;
  int threads = 0;
};

// The summary line under the table: valid share, position RMSE and direction accuracy.
std::string summary(const eval::BenchResult& r) {
  for (const auto& row : r.results) {
    if (row.condition != "all") continue;
    return fmt::format("{} on {}: {} observation(s), valid {} ({:.3f}), position RMSE {:.4f} m, direction accuracy {:.3f}",
                       row.estimator, row.protocol, row.n, row.n_valid, row.valid_fraction, row.position_rmse_m,
                       row.direction_accuracy);
  }
  return "no observations";
}

int estimate(const EstimateArgs& a) {
  const eval::ExperimentConfig full = eval::ExperimentConfig::load(a.config, a.overrides);
  const std::size_t index = eval::find_estimator(full, a.estimator);
  eval::ExperimentConfig cfg = eval::narrowed(full, index, eval::find_protocol(full, a.protocol));
  cfg.conditions = {"all"};
  spdlog::info("estimate: {} of {} under {}{}", eval::estimator_name(cfg.estimators[0]), a.config,
               cfg.protocols[0].result_name(), a.cases.empty() ? "" : fmt::format(", {} case(s)", a.cases.size()));

  std::unique_ptr<ProgressBar> bar;
  const eval::BenchProgress progress = stage_progress_bars(bar);
  eval::BenchOptions options;
  options.threads = a.threads;
  options.cache_dir = a.cache;
  options.only_cases = a.cases;
  const eval::BenchResult result = eval::run_bench(cfg, options, progress);
  if (!a.csv.empty()) {
    write_file_atomically(a.csv, eval::predictions_csv(result.predictions));
    spdlog::info("predictions: {}", a.csv);
  }
  std::cout << eval::estimates_table(result.predictions) << summary(result) << "\n";
  return kOk;
}

}  // namespace

void add_estimate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EstimateArgs>();
  auto* cmd = app.add_subcommand(
      "estimate",
      "Run one estimator of an experiment over a protocol's test split and print every estimate beside the\n"
      "truth (position, error, SDs, direction probabilities, latency, the modalities it came from, or why it\n"
      "is invalid). The estimator is fitted on the protocol's training split as trifuse bench fits it.\n"
      "Example: trifuse estimate configs/experiments/geometric.yaml -e acoustic_trilateration --case x080_y070_R");
  cmd->add_option("config", args->config, "Experiment config (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--estimator,-e", args->estimator, "Estimator name (default: the first of the experiment)");
  cmd->add_option("--protocol,-p", args->protocol, "Protocol result name, e.g. paper (default: the first)");
  cmd->add_option("--case,-c", args->cases, "Test only this case (repeatable; default: every test case)")
      ->allow_extra_args(false);
  cmd->add_option("--csv", args->csv, "Also write the estimates to this file (predictions.csv columns)");
  cmd->add_option("--cache", args->cache, "Dataset cache directory (default: the config's cache_dir)");
  cmd->add_option("--threads,-j", args->threads, "Worker threads (default: config `threads`, 0 = all cores)");
  add_set_option(*cmd, args->overrides);
  cmd->callback([&exit_code, args]() { exit_code = estimate(*args); });
}

}  // namespace trifuse::cli
