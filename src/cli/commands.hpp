// The trifuse command's subcommands. Each add_*_command() registers one subcommand on the app;
// its callback stores the process exit code in `exit_code` (0 ok, 1 error, 2 not available).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace trifuse::cli {

/// Exit codes shared by every subcommand.
enum ExitCode : int { kOk = 0, kError = 1, kNotAvailable = 2 };

void add_simulate_command(CLI::App& app, int& exit_code);
void add_dataset_command(CLI::App& app, int& exit_code);
void add_info_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_train_command(CLI::App& app, int& exit_code);
void add_fit_command(CLI::App& app, int& exit_code);
void add_estimate_command(CLI::App& app, int& exit_code);

/// Adds `--set KEY=VALUE` (repeatable) to a subcommand.
void add_set_option(CLI::App& cmd, std::vector<std::string>& overrides);

}  // namespace trifuse::cli
