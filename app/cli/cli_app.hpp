#pragma once
// ambstudio-cli (DESIGN.md, "Command-line contract"): subcommands, one JSON object on stdout with
// --json, progress on stderr, exit codes 0 ok, 2 usage, 3 invalid input, 4 numerical failure, 5 cancelled
// (SIGINT, SIGTERM), 1 other.
#include <functional>
#include <iosfwd>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "jobs/cancellation.hpp"

namespace CLI {
class App;
}

namespace ambstudio::cli {

enum ExitCode { kOk = 0, kOther = 1, kUsage = 2, kInvalidInput = 3, kNumericalFailure = 4, kCancelled = 5 };

/// What a command hands back: the JSON summary, and a line for humans when --json is not given.
struct CommandResult {
  nlohmann::json summary;
  std::string text;
};

/// Runs the command line; returns the exit code. Output goes to the given streams.
int run_cli(int argc, char** argv, std::ostream& out, std::ostream& err);

/// The non-finite guard of every command's result: throws NumericalFailure naming the first NaN or Inf
/// number of the summary by its key path (JSON would print it as null). Commands say null on purpose.
void require_finite_summary(const nlohmann::json& summary);

/// SIGINT and SIGTERM end the command with exit 5 ("cancelled") and leave no temporary file: see
/// polled_interrupt_token. For the executable only (tests run commands in-process without them).
void install_interrupt_handlers();

/// The token a long command polls (e.g. the simulator's options.cancel): a signal cancels it, and the
/// command unwinds as for any error. A command that never asks for it is ended at once by a signal.
const jobs::CancellationToken& polled_interrupt_token();

/// Progress on stderr as one rewritten line; end_progress_line clears it before anything else is printed.
void show_progress(std::ostream& err, const std::string& what, double fraction);
void end_progress_line(std::ostream& err);

/// Applies the `--set key=value` items to `overrides` in order: the last --set of a key wins. Throws InvalidInput
/// for an item without '=' (amb::parse_override).
void apply_set_options(const std::vector<std::string>& sets, std::map<std::string, std::string>& overrides);

// Registration of each command (one file per command).
void add_figure_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_mu_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_simulate_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_lti_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_fagraph_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_identify_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_identify_amb_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_diagnose_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_discrepancy_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_weights_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);
void add_montecarlo_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action);

}  // namespace ambstudio::cli
