// The trifuse command: simulate, dataset check, train, fit, bench, info, estimate.
#include <exception>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "trifuse/core/build_info.hpp"
#include "trifuse/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"trifuse: leader localization for follower underwater vehicles from a binocular camera,\n"
               "ultrasonic rangers and a pressure-port array. Run `trifuse <command> --help` for details."};
  app.set_version_flag("--version", std::string(trifuse::build_info::kVersion) + " (" +
                                        trifuse::build_info::kGitRevision + ")");
  bool verbose = false;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "Log debug messages");
  app.add_flag("-q,--quiet", quiet, "Log warnings and errors only");
  app.require_subcommand(1);

  int exit_code = trifuse::cli::kOk;
  trifuse::cli::add_simulate_command(app, exit_code);
  trifuse::cli::add_dataset_command(app, exit_code);
  trifuse::cli::add_info_command(app, exit_code);
  trifuse::cli::add_bench_command(app, exit_code);
  trifuse::cli::add_train_command(app, exit_code);
  trifuse::cli::add_fit_command(app, exit_code);
  trifuse::cli::add_estimate_command(app, exit_code);
  // Logs go to stderr; stdout carries only a command's results (problem lines, YAML).
  spdlog::set_default_logger(spdlog::stderr_color_mt("trifuse"));
  app.parse_complete_callback([&]() {
    spdlog::set_pattern("[%H:%M:%S] [%^%l%$] %v");
    spdlog::set_level(verbose ? spdlog::level::debug : quiet ? spdlog::level::warn : spdlog::level::info);
  });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const trifuse::ConfigError& e) {
    for (const auto& p : e.problems()) spdlog::error("{}", p);
    return trifuse::cli::kError;
  } catch (const trifuse::Error& e) {
    spdlog::error("{}", e.what());
    return trifuse::cli::kError;
  } catch (const std::exception& e) {
    spdlog::error("unexpected error: {}", e.what());
    return trifuse::cli::kError;
  }
  return exit_code;
}
