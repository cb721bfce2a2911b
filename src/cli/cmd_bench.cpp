// trifuse bench: runs a benchmark experiment and writes its results.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/eval/bench.hpp"
#include "trifuse/eval/experiment_config.hpp"

namespace trifuse::cli {

namespace {

struct BenchArgs {
  std::string config;
  std::string out;
  std::string cache;
  std::vector<std::string> overrides;
  int threads = 0;
  bool refresh = false;
  bool print_config = false;
  bool no_figures = false;
};

// scripts/bench_figures.py: installed beside the configs, or in the source tree of this build.
std::string figures_script() {
  namespace fs = std::filesystem;
  for (const char* dir : {TRIFUSE_INSTALLED_SCRIPTS_DIR, TRIFUSE_SOURCE_SCRIPTS_DIR}) {
    const fs::path p = fs::path(dir) / "bench_figures.py";
    if (fs::exists(p)) return p.string();
  }
  return "";
}


int bench(const BenchArgs& a) {
  const eval::ExperimentConfig cfg = eval::ExperimentConfig::load(a.config, a.overrides);
  if (a.print_config) {
    std::cout << "# resolved from " << a.config << "\n" << config::dump(config::to_yaml(cfg)) << "\n";
    return kOk;
  }
  const std::string out = a.out.empty() ? "out/bench/" + cfg.name : a.out;
  spdlog::info("experiment {} ({}): {} dataset(s), {} protocol(s), {} estimator(s)", cfg.name, a.config,
               cfg.datasets.size(), cfg.protocols.size(), cfg.estimators.size());
  for (const auto& o : a.overrides) spdlog::info("  --set {}", o);

  std::unique_ptr<ProgressBar> bar;
  const eval::BenchProgress progress = stage_progress_bars(bar);
  eval::BenchOptions options;
  options.threads = a.threads;
  options.cache_dir = a.cache;
  options.refresh = a.refresh;
  const eval::BenchResult result = eval::run_bench(cfg, options, progress);
  spdlog::info("writing results{}", a.no_figures ? "" : " and figures");
  const std::string script = figures_script();
  if (!a.no_figures && script.empty()) spdlog::warn("figures: bench_figures.py not found; report.md has no figures");
  eval::write_bench_outputs(out, cfg, result,
                            a.no_figures || script.empty() ? eval::FigureMaker{} : eval::script_figure_maker(script));
  std::cout << eval::comparison_table(result) << "\n";
  std::cout << "results: " << out << "/metrics.json, " << out << "/predictions.csv, " << out << "/run.yaml, "
            << out << "/figures/\n";
  std::cout << "report: " << out << "/report.md\n";
  spdlog::info("bench {} done in {:.1f} s on {} thread(s)", cfg.name, result.wall_s, result.threads);
  return kOk;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand(
      "bench",
      "Run a benchmark experiment (configs/experiments/*.yaml): simulate or open its datasets, split them by\n"
      "protocol, fit every estimator on the training split, run the test split on every core, and write\n"
      "metrics.json, predictions.csv and run.yaml. Example: trifuse bench configs/experiments/geometric.yaml");
  cmd->add_option("config", args->config, "Experiment config (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", args->out, "Output directory (default out/bench/<experiment name>)");
  cmd->add_option("--cache", args->cache, "Dataset cache directory (default: the config's cache_dir)");
  add_set_option(*cmd, args->overrides);
  cmd->add_option("--threads,-j", args->threads, "Test worker threads (default: config `threads`, 0 = all cores)");
  cmd->add_flag("--refresh", args->refresh, "Simulate cached datasets anew");
  cmd->add_flag("--print-config", args->print_config, "Print the fully resolved experiment and exit");
  cmd->add_flag("--no-figures", args->no_figures, "Skip the PNG figures (report.md and the data files only)");
  cmd->callback([&exit_code, args]() { exit_code = bench(*args); });
}

}  // namespace trifuse::cli
