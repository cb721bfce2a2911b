// estimate: its layer comes in a later issue. Until then it says so and exits 2, so scripts can
// tell "not yet" from "failed".
#include <spdlog/spdlog.h>

#include "commands.hpp"

namespace trifuse::cli {

namespace {
void add_pending(CLI::App& app, int& exit_code, const std::string& name, const std::string& help,
                 const std::string& layer) {
  auto* cmd = app.add_subcommand(name, help);
  cmd->allow_extras();
  cmd->callback([&exit_code, name, layer]() {
    spdlog::error("`trifuse {}` needs the {} layer, which this build does not have yet", name, layer);
    exit_code = kNotAvailable;
  });
}
}  // namespace

void add_pending_commands(CLI::App& app, int& exit_code) {
  add_pending(app, exit_code, "estimate",
              "Run one estimator over a dataset or a live stream and print its estimates.", "fusion");
}

void add_set_option(CLI::App& cmd, std::vector<std::string>& overrides) {
  cmd.add_option("--set", overrides,
                 "Override a config value before validation: --set dotted.key=value (repeatable;\n"
                 "the value is YAML, e.g. --set camera.width_px=640 --set rangers[0].yaw_deg=-12)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace trifuse::cli
