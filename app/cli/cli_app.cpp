#include "app/cli/cli_app.hpp"

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>

#include "core/errors.hpp"

namespace ambstudio::cli {
namespace {

// One line for stderr/JSON: the error message and the exit code it maps to.
int report(const std::string& kind, const std::string& message, int code, bool json, std::ostream& out,
           std::ostream& err) {
  if (json) out << nlohmann::json{{"ok", false}, {"error", kind}, {"message", message}, {"exit_code", code}}.dump() << "\n";
  err << "ambstudio-cli: " << message << "\n";
  return code;
}

}  // namespace

int run_cli(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"AMB Studio command line: robustness estimation of (self-sensing) active magnetic bearings",
               "ambstudio-cli"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ambstudio-cli ") + AMBSTUDIO_VERSION);
  bool json = false;
  app.add_flag("--json", json, "Print one JSON object on stdout and nothing else there");
  std::function<CommandResult()> action;
  auto set_action = [&](std::function<CommandResult()> a) { action = std::move(a); };
  add_figure_command(app, set_action);
  add_benchmark_command(app, set_action);
  add_simulate_command(app, set_action);
  add_lti_command(app, set_action);
  for (auto* sub : app.get_subcommands({})) sub->add_flag("--json", json, "Print one JSON object on stdout");

  // A usage error can stop the parser before it stores --json, which must still hold for the error report.
  for (int k = 1; k < argc; ++k) json = json || std::string(argv[k]) == "--json";
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kOk;
  } catch (const CLI::CallForVersion&) {
    out << app.version() << "\n";
    return kOk;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {
      app.exit(e, out, err);
      return kOk;
    }
    return report("usage", e.what(), kUsage, json, out, err);
  }
  try {
    CommandResult r = action();
    if (json) {
      r.summary["ok"] = true;
      out << r.summary.dump() << "\n";
    } else {
      out << r.text << (r.text.empty() || r.text.back() == '\n' ? "" : "\n");
    }
    return kOk;
  } catch (const InvalidInput& e) {
    return report("invalid_input", e.what(), kInvalidInput, json, out, err);
  } catch (const NumericalFailure& e) {
    return report("numerical_failure", e.what(), kNumericalFailure, json, out, err);
  } catch (const std::exception& e) {
    return report("error", e.what(), kOther, json, out, err);
  }
}

}  // namespace ambstudio::cli
