// trifuse simulate: writes a tri-modal dataset from a simulator config.
#include <iostream>
#include <thread>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/eval/simulated_dataset.hpp"
#include "trifuse/sim/simulator.hpp"

namespace trifuse::cli {

namespace {

struct SimulateArgs {
  std::string config;
  std::string out;
  std::vector<std::string> overrides;
  int threads = 0;
  bool overwrite = false;
  bool print_config = false;
};

int simulate(const SimulateArgs& a) {
  const sim::SimConfig config = sim::SimConfig::load(a.config, a.overrides);
  if (a.print_config) {
    std::cout << "# resolved from " << a.config << "\n" << config::dump(eval::generator_config(config)) << "\n";
    return kOk;
  }
  if (a.out.empty()) throw ConfigError({"simulate: --out DIR is required"});
  const sim::Simulator simulator(config);
  spdlog::info("loaded {}{}: variant {}, seed {}, {} cases x {} frames at {}x{}, water '{}'", a.config,
               a.overrides.empty() ? "" : " with " + std::to_string(a.overrides.size()) + " override(s)",
               config::dump(config::Writer::encode(config.variant)), config.seed, simulator.cases().size(),
               config.timeline.frames_per_case, config.camera.width_px, config.camera.height_px, config.water.name);
  for (const auto& o : a.overrides) spdlog::info("  --set {}", o);
  spdlog::debug("resolved config:\n{}", config::dump(eval::generator_config(config)));

  ProgressBar bar("simulate", simulator.cases().size());
  eval::simulate_dataset(simulator, a.out, {a.overwrite, a.threads}, [&](std::size_t, std::size_t) { bar.tick(); });
  bar.finish();
  spdlog::info("wrote {} cases to {}", simulator.cases().size(), a.out);
  return kOk;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Simulate a tri-modal dataset (camera, rangers, pressure array) from CONFIG (configs/sim/*.yaml)\n"
      "and write it in the trifuse dataset format. Cases run in parallel; the same config and seed\n"
      "give the same bytes. Example: trifuse simulate configs/sim/quick.yaml --out data/quick --set seed=3");
  cmd->add_option("config", args->config, "Simulator config (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", args->out, "Output dataset directory");
  add_set_option(*cmd, args->overrides);
  cmd->add_option("--threads,-j", args->threads, "Worker threads (default: config `threads`, 0 = all cores)");
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing dataset at --out (after the new one is complete)");
  cmd->add_flag("--print-config", args->print_config, "Print the fully resolved config and exit");
  cmd->callback([&exit_code, args]() { exit_code = simulate(*args); });
}

}  // namespace trifuse::cli
