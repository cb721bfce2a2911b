// The `--set dotted.key=value` option every command that reads a config accepts.
#include "commands.hpp"

namespace trifuse::cli {

void add_set_option(CLI::App& cmd, std::vector<std::string>& overrides) {
  cmd.add_option("--set", overrides,
                 "Override a config value before validation: --set dotted.key=value (repeatable;\n"
                 "the value is YAML, e.g. --set camera.width_px=640 --set rangers[0].yaw_deg=-12)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace trifuse::cli
