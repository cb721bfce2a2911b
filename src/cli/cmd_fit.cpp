// trifuse fit: fits one estimator of an experiment on one protocol's training split, as trifuse
// bench would, and saves it (OUT/estimator.yaml and the files it names) for vehicle software or
// another experiment to load with {file: OUT/estimator.yaml} instead of fitting again.
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "trifuse/eval/experiment_config.hpp"
#include "trifuse/eval/fit_run.hpp"

namespace trifuse::cli {

namespace {

struct FitArgs {
  std::string config;
  eval::FitRequest request;
  std::vector<std::string> overrides;
};

int fit(const FitArgs& a) {
  const eval::ExperimentConfig cfg = eval::ExperimentConfig::load(a.config, a.overrides);
  std::unique_ptr<ProgressBar> bar;
  const eval::BenchProgress progress = stage_progress_bars(bar);
  const eval::FitRunResult r = eval::run_fit(cfg, a.request, progress);
  bar.reset();
  std::cout << "fitted " << r.estimator << " on " << r.train_observations << " observations (the " << r.protocol << ") in "
            << fmt::format("{:.1f}", r.seconds) << " s\nsaved: " << r.config << " (load it with {file: " << r.config
            << "})\nverified: the saved estimator answers as the fitted one on " << r.verified
            << " test observation(s)\n";
  return kOk;
}

}  // namespace

void add_fit_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<FitArgs>();
  auto* cmd = app.add_subcommand(
      "fit",
      "Fit one estimator of an experiment on one protocol's training split, as trifuse bench would, and save it\n"
      "as OUT/estimator.yaml (with any weights it needs beside it), checked to answer as the fitted one on test\n"
      "observations. Load it with {file: OUT/estimator.yaml} in an experiment or vehicle config. Example:\n"
      "  trifuse fit configs/experiments/geometric.yaml -e acoustic_trilateration --out out/fitted/acoustic");
  cmd->add_option("config", args->config, "Experiment config (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", args->request.out_dir, "Output directory (replaced as a whole)")->required();
  cmd->add_option("--estimator,-e", args->request.estimator, "Estimator name (default: the first)");
  cmd->add_option("--protocol,-p", args->request.protocol, "Protocol result name, e.g. paper_random (default: the first)");
  cmd->add_option("--verify", args->request.verify, "Test observations the saved estimator must answer identically")
      ->capture_default_str();
  cmd->add_flag("--all-frames", args->request.all_frames,
                "Fit on every frame of the protocol's dataset (deployment: nothing held out, checked on training frames)");
  cmd->add_option("--threads,-j", args->request.threads, "Threads for simulating a missing dataset (0: every core)");
  add_set_option(*cmd, args->overrides);
  cmd->callback([&exit_code, args]() { exit_code = fit(*args); });
}

}  // namespace trifuse::cli
