// `ambstudio-cli lti --model FILE`: stability, poles, zeros, DC gain, norms and (SISO) margins of a
// state-space model file (DESIGN.md command-line contract; keys in app/README.md, built by
// reports::lti_report, which the GUI's model properties show as well).
#include <CLI/CLI.hpp>
#include <memory>

#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "app/common/lti_report.hpp"
#include "core/errors.hpp"
#include "io/model_file.hpp"

namespace ambstudio::cli {
namespace {

CommandResult lti_properties(const std::string& model_path) {
  const lti::StateSpace model = io::read_model(model_path);  // InvalidInput naming file and field: exit 3
  CommandResult r;
  try {
    r.summary = reports::lti_report(model);
  } catch (const InvalidInput& e) {  // a model the file holds, but whose analysis overflows (entries near 1e308)
    throw NumericalFailure(model_path + ": the analysis failed (" + e.what() + ")");
  }
  r.summary["model"] = model_path;
  r.text = model_path + ": " + reports::lti_report_text(r.summary);
  return r;
}

}  // namespace

void add_lti_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto model = std::make_shared<std::string>();  // owned by the callback, as long as the command lives
  auto* cmd =
      app.add_subcommand("lti", "Stability, poles, zeros, DC gain, H-infinity/H2 norms and SISO margins of a model");
  cmd->add_option("--model", *model, "State-space model file (JSON, DESIGN.md \"File formats\")")->required()->check(non_empty());
  cmd->callback([model, set_action] { set_action([model] { return lti_properties(*model); }); });
}

}  // namespace ambstudio::cli
