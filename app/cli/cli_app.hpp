#pragma once
// ambstudio-cli (DESIGN.md, "Command-line contract"): subcommands, one JSON object on stdout with
// --json, progress on stderr, exit codes 0 ok, 2 usage, 3 invalid input, 4 numerical failure, 1 other.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace ambstudio::cli {

enum ExitCode { kOk = 0, kOther = 1, kUsage = 2, kInvalidInput = 3, kNumericalFailure = 4 };

/// What a command hands back: the JSON summary, and a line for humans when --json is not given.
struct CommandResult {
  nlohmann::json summary;
  std::string text;
};

/// Runs the command line; returns the exit code. Output goes to the given streams.
int run_cli(int argc, char** argv, std::ostream& out, std::ostream& err);

// Registration of each command (one file per command).
void add_figure_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_benchmark_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_simulate_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_lti_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);

}  // namespace ambstudio::cli
