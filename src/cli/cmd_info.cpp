// trifuse info: what this build is and has (version, layers, estimators), and the default rig.
#include <iostream>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "trifuse/core/build_info.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/estimator_registry.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/eval/builtin_estimators.hpp"

namespace trifuse::cli {

void add_info_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("info", "Print the version, build options, available layers and registered\n"
                                         "estimators; --rig prints the paper's sensor rig as YAML.");
  auto rig = std::make_shared<bool>(false);
  cmd->add_flag("--rig", *rig, "Print the default (paper) sensor rig as YAML, a starting point for rig files");
  cmd->callback([&exit_code, rig]() {
    if (*rig) {
      std::cout << "# trifuse sensor rig (the paper's head)\n"
                << config::dump(SensorRig::paper_default().to_yaml()) << "\n";
      exit_code = kOk;
      return;
    }
    std::cout << "trifuse " << build_info::kVersion << " (" << build_info::kGitRevision << ")\n"
              << "  compiler:   " << build_info::kCompiler << ", " << build_info::kBuildType << "\n"
              << "  layers:     core data sim fusion eval" << (build_info::kWithGeometry ? " geometry" : "")
              << (build_info::kWithTorch ? " learned" : "") << "\n"
              << "  simulator:  variants paper, field, offgrid, faults, trajectory\n";
    const EstimatorRegistry& registry = eval::builtin_registry();
    const auto types = registry.types();
    std::cout << "  estimators: " << (types.empty() ? "none in this build" : "")
              << "\n";
    for (const auto& t : types) std::cout << "    " << t << ": " << registry.description(t) << "\n";
    exit_code = kOk;
  });
}

}  // namespace trifuse::cli
