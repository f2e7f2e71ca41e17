#pragma once
// The `uavplan` subcommands. Each registers itself on the CLI11 app and
// returns the process exit code when run.
#include <CLI/CLI.hpp>
#include <functional>

namespace uavplan::cli {

enum ExitCode : int { kSuccess = 0, kBadInput = 2, kNoFeasiblePath = 3, kSystemError = 4, kCanceled = 5 };

/// A subcommand's action, run after parsing.
using Action = std::function<int()>;

/// Runs `body`; any exception becomes one line on stderr and exit code 2.
int exit_code_of(const std::function<int()>& body);

Action add_plan_command(CLI::App& app);
Action add_evaluate_command(CLI::App& app);
Action add_world_command(CLI::App& app);
Action add_status_command(CLI::App& app);
Action add_set_default_planner_command(CLI::App& app);
Action add_set_world_command(CLI::App& app);
Action add_launch_command(CLI::App& app);
Action add_bench_command(CLI::App& app);
Action add_energy_bench_command(CLI::App& app);
Action add_optimum_command(CLI::App& app);

}  // namespace uavplan::cli
