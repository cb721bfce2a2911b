// The trifuse command: simulate, dataset check, train, bench, info, estimate.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "trifuse/core/build_info.hpp"

int main(int argc, char** argv) {
  CLI::App app{"trifuse: leader localization for follower underwater vehicles"};
  app.set_version_flag("--version", trifuse::build_info::kVersion);
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
