// trifuse info: what this build is and has (version, layers, estimators), and the default rig;
// with --model, what a learned network configuration costs (parameters, MACs, latency).
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "trifuse/core/build_info.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/eval/builtin_estimators.hpp"
#if TRIFUSE_HAS_LEARNED
#include "trifuse/learned/learned_estimator.hpp"
#include "trifuse/learned/network_config.hpp"
#include "trifuse/learned/network_summary.hpp"
#endif

namespace trifuse::cli {

namespace {

struct InfoArgs {
  bool rig = false;
  std::string model;
  std::string checkpoint;
  int input_px = 0;
  bool json = false;
  bool time = false;
  int threads = 1;
  int runs = 50;
  std::vector<std::string> overrides;
};

void print_build() {
  std::cout << build_info::version_line() << "\n"
            << "  compiler:   " << build_info::kCompiler << ", " << build_info::kBuildType << "\n"
            << "  layers:     core data sim fusion eval" << (build_info::kWithGeometry ? " geometry" : "")
            << (build_info::kWithTorch ? " learned" : "") << "\n"
            << "  simulator:  variants paper, field, offgrid, faults, trajectory\n";
  const EstimatorRegistry& registry = eval::builtin_registry();
  const auto types = registry.types();
  std::cout << "  estimators: " << (types.empty() ? "none registered" : "") << "\n";
  for (const auto& t : types) std::cout << "    " << t << ": " << registry.description(t) << "\n";
}

#if TRIFUSE_HAS_LEARNED
/// 1733083 -> "1,733,083".
std::string grouped(std::int64_t v) {
  std::string s = std::to_string(v);
  for (int i = static_cast<int>(s.size()) - 3; i > (v < 0 ? 1 : 0); i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}

nlohmann::json to_json(const learned::ModuleCost& c) {
  return {{"params", c.params}, {"macs", c.macs}, {"flops_ptflops_style", c.flops_ptflops_style}};
}

int print_model(const InfoArgs& a) {
  learned::NetworkConfig cfg = learned::NetworkConfig::load(a.model, a.overrides);
  if (a.input_px > 0) {
    cfg.input.size_px = a.input_px;
    const auto problems = cfg.validate();
    if (!problems.empty()) {
      for (const auto& p : problems) spdlog::error("--input {}: {}", a.input_px, p.to_string());
      return kError;
    }
  }
  const learned::NetworkSummary s = learned::summarize_network(cfg);
  std::optional<learned::LatencyStats> latency;
  if (a.time) latency = learned::measure_latency(cfg, a.threads, a.runs);

  if (a.json) {
    nlohmann::json j = to_json(s.total);
    j["model"] = a.model;
    j["input_px"] = s.input_px;
    j["modules"] = nlohmann::json::object();
    for (const auto& c : s.modules) j["modules"][c.module] = to_json(c);
    j["submodules"] = nlohmann::json::object();
    for (const auto& c : s.submodules) j["submodules"][c.module] = to_json(c);
    if (latency) {
      j["latency_ms_median"] = latency->median_ms;
      j["latency_ms_min"] = latency->min_ms;
      j["latency_ms_max"] = latency->max_ms;
      j["latency_runs"] = latency->runs;
      j["threads"] = latency->threads;
    }
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::cout << "model " << a.model << " at " << s.input_px << "x" << s.input_px << "x" << cfg.image_channels()
            << " image, " << cfg.input.pressure_ports << " x " << cfg.input.pressure_samples << " pressure (batch 1)\n"
            << "  macs: conv, linear and LSTM gate multiply-adds; flops_ptflops_style: also bias, BN, ReLU,\n"
            << "  pooling and LSTM elementwise terms (NETWORK.md, counting convention)\n\n";
  const auto row = [](const learned::ModuleCost& c, int indent) {
    std::cout << std::string(static_cast<std::size_t>(indent), ' ') << std::left << std::setw(28 - indent) << c.module
              << std::right << std::setw(12) << grouped(c.params) << std::setw(16) << grouped(c.macs)
              << std::setw(22) << grouped(c.flops_ptflops_style) << "\n";
  };
  std::cout << std::left << std::setw(28) << "module" << std::right << std::setw(12) << "params" << std::setw(16)
            << "macs" << std::setw(22) << "flops_ptflops_style" << "\n";
  for (const auto& c : s.modules) {
    row(c, 0);
    for (const auto& sub : s.submodules)
      if (sub.module.rfind(c.module + ".", 0) == 0) row(sub, 2);
  }
  row(s.total, 0);
  if (latency)
    std::cout << "\nlatency_ms_median: " << std::fixed << std::setprecision(2) << latency->median_ms << " (min "
              << latency->min_ms << ", max " << latency->max_ms << "; " << latency->runs << " batch-1 runs, "
              << latency->threads << " thread" << (latency->threads == 1 ? "" : "s") << ")\n";
  return kOk;
}
#endif

}  // namespace

void add_info_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("info", "Print the version, build options, available layers and registered\n"
                                         "estimators; --rig prints the paper's sensor rig as YAML; --model prints\n"
                                         "a learned network's parameters and MACs per module.");
  auto args = std::make_shared<InfoArgs>();
  cmd->add_flag("--rig", args->rig, "Print the default (paper) sensor rig as YAML, a starting point for rig files");
  cmd->add_option("--model", args->model, "A network config (configs/models/*.yaml): print its costs per module")
      ->check(CLI::ExistingFile);
  cmd->add_option("--input", args->input_px, "Square input image side [px] (default: the config's input.size_px)")
      ->check(CLI::Range(32, 4096));
  cmd->add_option("--checkpoint", args->checkpoint, "A trained checkpoint: print its architecture, recipe and history (JSON)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", args->json, "With --model: print JSON (params, macs, flops_ptflops_style, latency_ms_median)");
  cmd->add_flag("--time", args->time, "With --model: also measure the median batch-1 inference latency");
  cmd->add_option("--threads", args->threads, "With --time: LibTorch threads (default 1)")->check(CLI::Range(1, 256));
  cmd->add_option("--runs", args->runs, "With --time: timed runs (default 50)")->check(CLI::Range(1, 100000));
  add_set_option(*cmd, args->overrides);
  cmd->callback([&exit_code, args]() {
    if (args->rig) {
      std::cout << "# trifuse sensor rig (the paper's head)\n"
                << config::dump(SensorRig::paper_default().to_yaml()) << "\n";
      exit_code = kOk;
      return;
    }
    if (!args->checkpoint.empty()) {
#if TRIFUSE_HAS_LEARNED
      std::cout << learned::checkpoint_summary_json(args->checkpoint) << "\n";
      exit_code = kOk;
#else
      spdlog::error("info --checkpoint: this build has no learned layer (configure with -DTRIFUSE_WITH_TORCH=ON)");
      exit_code = kNotAvailable;
#endif
      return;
    }
    if (!args->model.empty()) {
#if TRIFUSE_HAS_LEARNED
      exit_code = print_model(*args);
#else
      spdlog::error("info --model: this build has no learned layer (configure with -DTRIFUSE_WITH_TORCH=ON)");
      exit_code = kNotAvailable;
#endif
      return;
    }
    print_build();
    exit_code = kOk;
  });
}

}  // namespace trifuse::cli
