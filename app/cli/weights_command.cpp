// `ambstudio-cli weights`: an uncertainty weight fitted to an ETFE (engine/uncertainty, reference section
// 4.4.3), DESIGN.md command-line contract; options and summary keys in app/README.md and
// engine/uncertainty/README.md.
#include <CLI/CLI.hpp>
#include <memory>

#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "core/message_text.hpp"
#include "io/model_file.hpp"
#include "uncertainty/weight_fit.hpp"

namespace ambstudio::cli {
namespace {

struct WeightsArgs {
  std::string etfe, method = "lowest-order", out;
  uncertainty::WeightFitOptions options;
};

CommandResult run_weights(const WeightsArgs& a) {
  uncertainty::WeightFitOptions options = a.options;
  options.method = uncertainty::weight_fit_method_from_string(a.method);  // InvalidInput: exit 3
  const uncertainty::MagnitudeData data = uncertainty::read_magnitude_data(a.etfe);
  const uncertainty::WeightFit fit = uncertainty::fit_weight(data, options);
  CommandResult r;
  r.summary = uncertainty::weight_fit_to_json(fit);
  r.summary["etfe"] = a.etfe;
  r.summary["samples"] = data.frequency_hz.size();
  require_finite_summary(r.summary);
  if (!a.out.empty()) {
    lti::StateSpace model = uncertainty::weight_state_space(fit);
    model.meta["etfe"] = a.etfe;
    io::write_model(a.out, model);
    r.summary["out"] = a.out;
  }
  r.text = std::string(uncertainty::to_string(fit.method)) + ": " + std::to_string(fit.order_num) + " zeros, " +
           std::to_string(fit.order_den) + " poles; worst under-bound " + format_number(fit.deviation.max_under_db, 3) +
           " dB, over-bound " + format_number(fit.deviation.max_over_db, 3) + " dB (tolerance " +
           format_number(fit.tol_db) + " dB " + (fit.within_tolerance ? "met" : "not met") + ")" +
           (a.out.empty() ? "" : ", wrote " + a.out);
  return r;
}

}  // namespace

void add_weights_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<WeightsArgs>();
  auto* cmd = app.add_subcommand("weights", "Fit an uncertainty weight over-bounding an ETFE's magnitude (section 4.4.3)");
  cmd->add_option("--etfe", a->etfe,
                  "ETFE file (.csv or .mat): column frequency_hz [Hz] and magnitude (linear), or frequency_hz, re and im")
      ->required()
      ->check(non_empty());
  cmd->add_option("--method", a->method,
                  "thesis (section 4.4.3's Bode-asymptote algorithm) or lowest-order (fewest poles within --tol-db)")
      ->capture_default_str();
  cmd->add_option("--tol-db", a->options.tol_db,
                  "thesis: the ± thresholds of step 3(c); lowest-order: the largest over-bound above the upper envelope [dB]")
      ->capture_default_str();
  cmd->add_option("--peaks", a->options.peaks, "Log-spaced intervals of the peak envelope (the reference's twelve peaks)")
      ->capture_default_str();
  cmd->add_option("--max-order", a->options.max_order, "lowest-order: the most poles tried (1 … 20)")->capture_default_str();
  cmd->add_option("--out", a->out, "Write the weight as a state-space model file (JSON, DESIGN.md \"File formats\")")
      ->check(non_empty());
  cmd->callback([a, set_action] { set_action([a] { return run_weights(*a); }); });
}

}  // namespace ambstudio::cli
