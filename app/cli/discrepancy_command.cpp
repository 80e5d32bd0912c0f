// `ambstudio-cli discrepancy`: the residual between a model and measured data, traced to the effects the model
// lacks (engine/discrepancy, issue 12; DESIGN.md command-line contract; options and keys in app/README.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "amb/system_parameters.hpp"
#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "app/common/discrepancy_task.hpp"
#include "core/errors.hpp"
#include "discrepancy/discrepancy_analysis.hpp"
#include "io/atomic_file.hpp"
#include "io/model_file.hpp"
#include "io/time_series.hpp"
#ifndef AMBSTUDIO_NO_FIGURES
#include "app/common/discrepancy_page.hpp"
#include "widgets/headless_application.hpp"
#endif

namespace ambstudio::cli {
namespace {

struct DiscrepancyArgs {
  std::string data, model, out, augmented, linear, html, estimate, validate, method = "pem", order = "auto", focus = "simulation",
      initial_state = "estimate";
  std::vector<std::string> inputs, outputs, effects, sets;
  double rate = 0, split = 0.5;
  int point = 1;
  bool held_inputs = false;
  bool system = false;  ///< --model names a simulator system (reports::names_a_system)
  discrepancy::DiscrepancyOptions options;
};

// Every destination is checked before the analysis runs and before the first file is written (its folder
// exists, it is no directory or device), so that a bad third path does not leave the first file behind.
void check_destinations(const std::vector<std::string>& paths) {
  for (const std::string& p : paths)
    if (!p.empty()) io::discard_temporary(io::temporary_path_beside(p));
}

CommandResult run_discrepancy(const DiscrepancyArgs& a) {
  check_destinations({a.out, a.augmented, a.linear, a.html});
  io::ReadOptions ro;
  ro.rate_hz = a.rate;
  reports::DiscrepancyTask task;
  task.record = std::make_shared<const io::TimeSeries>(io::read_time_series(a.data, ro));
  task.data_name = a.data;
  task.inputs = a.inputs;
  task.outputs = a.outputs;
  if (!a.estimate.empty())
    task.split = ident::DataSplit{ident::parse_sample_range(a.estimate, "--estimate"), ident::parse_sample_range(a.validate, "--validate")};
  task.fraction = a.split;
  if (a.system) {
    std::map<std::string, std::string> overrides;
    apply_set_options(a.sets, overrides);
    task.system = amb::load_system(a.model, overrides), task.system_name = a.model, task.point = a.point;
    task.held_inputs = a.held_inputs;
  } else if (!a.model.empty()) {
    require(std::filesystem::exists(a.model), "--model",
            "'" + a.model + "' is neither a bundled system (" + [] {
              std::string n;
              for (const std::string& s : amb::bundled_system_names()) n += (n.empty() ? "" : ", ") + s;
              return n;
            }() + ") nor a file");
    task.model = std::make_shared<const lti::StateSpace>(io::read_model(a.model)), task.model_name = a.model;
  }
  task.options = a.options;
  task.options.effects = a.effects;
  task.options.method = ident::method_from_string(a.method);
  task.options.order = a.order == "auto" ? 0 : std::stoi(a.order);
  task.options.focus = a.focus == "simulation" ? ident::PemFocus::Simulation : ident::PemFocus::Prediction;
  task.options.estimate_initial_state = a.initial_state == "estimate";
  const reports::DiscrepancyRun run = reports::run_discrepancy(
      task, [](double f, const std::string& m) { show_progress(std::cerr, m, f); }, polled_interrupt_token());

  CommandResult r;
  r.summary = reports::discrepancy_summary(run.report);
  require_finite_summary(r.summary);
  r.text = run.simulator ? reports::simulator_discrepancy_text(*run.simulator, a.model) : reports::discrepancy_text(run.result);
  // Everything is formed before the first file is written: a page that fails to render leaves no report.
  const std::string linear = a.linear.empty() ? std::string() : io::model_to_json(reports::linear_part(run.result.model));
  std::string html;
#ifndef AMBSTUDIO_NO_FIGURES
  if (!a.html.empty()) {
    widgets::ensure_gui_application();
    html = reports::discrepancy_html(run.report, a.html);
  }
#endif
  if (!a.out.empty()) {
    io::write_text_atomically(a.out, run.report.dump(2) + "\n");
    r.summary["out"] = a.out, r.text += "\nwrote " + a.out;
  }
  if (!a.augmented.empty()) {
    io::write_text_atomically(a.augmented, discrepancy::augmented_model_to_json(run.result.model).dump(2) + "\n");
    r.summary["augmented_model"] = a.augmented, r.text += "\nwrote " + a.augmented;
  }
  if (!a.linear.empty()) {
    io::write_text_atomically(a.linear, linear);
    r.summary["linear_model"] = a.linear, r.text += "\nwrote " + a.linear;
  }
  if (!a.html.empty()) {
    io::write_text_atomically(a.html, html);
    r.summary["report"] = a.html, r.text += "\nwrote " + a.html;
  }
  return r;
}

}  // namespace

void add_discrepancy_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<DiscrepancyArgs>();
  discrepancy::DiscrepancyOptions& o = a->options;
  auto* cmd = app.add_subcommand("discrepancy",
                                 "Trace the residual between a model and measured data to the effects the model lacks");
  cmd->add_option("--data", a->data, "Record (CSV or .mat) holding the inputs and outputs")->required()->check(non_empty());
  cmd->add_option("--inputs", a->inputs, "Input signals (comma-separated names)")->required()->delimiter(',');
  cmd->add_option("--outputs", a->outputs, "Output signals (comma-separated names)")->required()->delimiter(',');
  cmd->add_option("--model", a->model, "State-space model file (DESIGN.md format; continuous models are ZOH-discretised), "
                                        "or a simulator system: a bundled name (sensed, self_sensing) or a system file "
                                        "(a JSON without \"kind\"; see app/README.md); default: a linear model fitted to "
                                        "the estimation part")
      ->check(non_empty());
  cmd->add_option("--point", a->point, "With a system: the injection point of the --inputs (1 reference [m], 2 controller "
                                       "output [A], 3 output [m]), as simulate's")
      ->check(CLI::Range(1, 3))->capture_default_str();
  cmd->add_flag("--held-inputs", a->held_inputs, "With a system: the --inputs columns are the held excitation samples "
                                                "themselves (default: a simulate record's anti-alias-filtered ref_x, ref_y)");
  cmd->add_option("--set", a->sets, "With a system: override a system key, key=value (repeatable), as simulate's");
  cmd->add_option("--rate", a->rate, "Sampling rate [Hz] of records without a time column")->check(finite_positive());
  auto* split = cmd->add_option("--split", a->split, "Estimation fraction of the record (the rest validates)")
                    ->check(finite_in(0, 1))->capture_default_str();
  auto* estimate = cmd->add_option("--estimate", a->estimate, "Estimation samples A:B (0-based, end exclusive)")->check(non_empty());
  auto* validate = cmd->add_option("--validate", a->validate, "Validation samples C:D (0-based, end exclusive)")->check(non_empty());
  estimate->needs(validate);
  validate->needs(estimate);
  split->excludes(estimate);
  cmd->add_option("--effects", a->effects, "Effects to consider (comma-separated; default the whole library: delay, "
                                           "extra_pole, resonance, periodic_disturbance, static_output_nonlinearity, "
                                           "static_input_nonlinearity, nonlinear_stiffness, saturation, hysteresis, "
                                           "bias, drift, cross_coupling, time_variation; with a system: sensor_delay, "
                                           "sensor_gain_error, imbalance, amplifier_dead_time, eddy_currents, hysteresis, "
                                           "misalignment)")
      ->delimiter(',');
  cmd->add_option("--method", a->method, "Without --model: the linear model's estimator")
      ->check(CLI::IsMember({"n4sid", "moesp", "pem", "arx"}))->capture_default_str();
  cmd->add_option("--order", a->order, "Without --model: its order, or auto (from the singular-value gap)")
      ->check(order_value())->capture_default_str();
  cmd->add_option("--focus", a->focus, "Without --model, with --method pem: the criterion")
      ->check(CLI::IsMember({"prediction", "simulation"}))->capture_default_str();
  cmd->add_option("--initial-state", a->initial_state,
                  "Validation: score the whole part from the initial state estimated on it, or from zero with the "
                  "start-up skipped")
      ->check(CLI::IsMember({"estimate", "zero"}))->capture_default_str();
  cmd->add_option("--max-effects", o.max_effects, "At most this many effects")->check(CLI::Range(0, 20))->capture_default_str();
  cmd->add_option("--min-improvement", o.min_improvement,
                  "An effect must cut the validation NRMSE by at least this fraction")
      ->check(finite_in(0, 0.99))->capture_default_str();
  cmd->add_option("--out", a->out, "Write the whole report (JSON, format ambstudio.discrepancy/1; with a system ambstudio.simulator_discrepancy/1) to FILE")->check(non_empty());
  cmd->add_option("--augmented-model", a->augmented,
                  "Write the augmented model (JSON, format ambstudio.augmented_model/1) to FILE")
      ->check(non_empty());
  cmd->add_option("--linear-model", a->linear,
                  "Write the augmented model's linear part as a state-space model file (for lti, mu, weights; what "
                  "is not linear is listed in its meta.left_out) to FILE")
      ->check(non_empty());
  auto* report = cmd->add_option("--report", a->html,
                                 "Write a self-contained HTML page (figures embedded) of the report to FILE.html")
                     ->check(non_empty())
                     ->check([](const std::string& v) {
                       const std::string ext = io::extension_of(v);
                       return ext == "html" || ext == "htm" ? std::string() : "expected a .html file name, got '" + v + "'";
                     });
  cmd->callback([a, cmd, set_action, report] {
    a->system = !a->model.empty() && reports::names_a_system(a->model);
    const auto given = [cmd](const char* option) { return cmd->count(option) > 0; };
    if (a->system) {
      for (const char* lti_only : {"--method", "--order", "--focus", "--estimate", "--validate", "--augmented-model", "--linear-model", "--initial-state"})
        if (given(lti_only))
          throw CLI::ValidationError(lti_only, std::string("not for a simulator system (--model ") + a->model +
                                                   "): it is an option of the state-space variant; the simulator "
                                                   "variant takes --point, --set and --split");
      if (report->count() > 0)
        throw CLI::ValidationError("--report", "the HTML page is for state-space models (or none) only; with a simulator "
                                               "system (--model " + a->model + ") write the JSON report with --out");
    } else if (a->model.empty() || std::filesystem::exists(a->model)) {  // (a missing file: exit 3 when it runs)
      for (const char* system_only : {"--point", "--set", "--held-inputs"})
        if (given(system_only))
          throw CLI::ValidationError(system_only, std::string("only with a simulator system as --model (a bundled name: ") +
                                                      "sensed, self_sensing, or a system file)" +
                                                      (a->model.empty() ? ", and no --model is given" : ", and '" + a->model + "' is a state-space model file"));
    }
#ifdef AMBSTUDIO_NO_FIGURES
    // The engine-only build has no Qt to draw the page's figures with.
    if (report->count() > 0)
      throw CLI::ValidationError("--report", "this build has no figures (engine-only, without Qt): HTML reports need the full build");
#else
    (void)report;
#endif
    set_action([a] { return run_discrepancy(*a); });
  });
}

}  // namespace ambstudio::cli
