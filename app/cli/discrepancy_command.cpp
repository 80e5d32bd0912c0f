// `ambstudio-cli discrepancy`: the residual between a model and measured data, traced to the effects the model
// lacks (engine/discrepancy, issue 12; DESIGN.md command-line contract; options and keys in app/README.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "core/errors.hpp"
#include "discrepancy/discrepancy_analysis.hpp"
#include "io/atomic_file.hpp"
#include "io/model_file.hpp"
#include "io/time_series.hpp"

namespace ambstudio::cli {
namespace {

struct DiscrepancyArgs {
  std::string data, model, out, augmented, estimate, validate, method = "pem", order = "auto", focus = "simulation";
  std::vector<std::string> inputs, outputs, effects;
  double rate = 0, split = 0.5;
  discrepancy::DiscrepancyOptions options;
};

std::string percent(double nrmse) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100 * nrmse);
  return buf;
}

std::string errors_text(const discrepancy::ErrorMeasures& e, const std::vector<std::string>& outputs) {
  std::string t;
  for (size_t i = 0; i < outputs.size(); ++i) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s NRMSE %s (RMS %.4g)", outputs[i].c_str(), percent(e.nrmse[Eigen::Index(i)]).c_str(),
                  e.rms[Eigen::Index(i)]);
    t += (i ? ", " : "") + std::string(buf);
  }
  return t;
}

std::string text_of(const discrepancy::DiscrepancyResult& r) {
  std::string t = "model: " + r.model_source + "\nbaseline (validation " + ident::sample_range_text(r.split.validation) +
                  "): " + errors_text(r.baseline, r.output_names);
  for (const discrepancy::FoundEffect& e : r.effects) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " (NRMSE × %.3g)", e.gain);
    t += "\n+ " + e.name + " at " + e.where + buf + ": " + e.params.dump();
  }
  if (r.effects.empty()) t += "\nno effect found";
  t += "\nfinal: " + errors_text(r.final, r.output_names) + "\nstopped: " + r.stop_reason;
  return t;
}

/// The summary on stdout: the report without its signatures and traces (the --out file has them).
nlohmann::json summary_of(nlohmann::json report) {
  for (const char* k : {"signature_before", "signature_after", "validation_traces", "augmented_model"}) report.erase(k);
  return report;
}

CommandResult run_discrepancy(const DiscrepancyArgs& a) {
  io::ReadOptions ro;
  ro.rate_hz = a.rate;
  const ident::IdentificationData data = ident::data_from_record(io::read_time_series(a.data, ro), a.inputs, a.outputs);
  const ident::DataSplit split = a.estimate.empty()
                                     ? ident::split_by_fraction(data.samples(), a.split)
                                     : ident::DataSplit{ident::parse_sample_range(a.estimate, "--estimate"),
                                                        ident::parse_sample_range(a.validate, "--validate")};
  ident::check_split(split, data.samples());
  std::optional<lti::StateSpace> model;
  if (!a.model.empty()) model = io::read_model(a.model);
  discrepancy::DiscrepancyOptions o = a.options;
  o.effects = a.effects;
  o.method = ident::method_from_string(a.method);
  o.order = a.order == "auto" ? 0 : std::stoi(a.order);
  o.focus = a.focus == "simulation" ? ident::PemFocus::Simulation : ident::PemFocus::Prediction;
  o.progress = [](double f, const std::string& m) { show_progress(std::cerr, m, f); };
  o.cancel = polled_interrupt_token();
  const discrepancy::DiscrepancyResult res = discrepancy::analyse_discrepancy(data, split, model, o);

  nlohmann::json report = discrepancy::report_to_json(res);
  report["data"] = a.data;
  report["model_file"] = a.model.empty() ? nlohmann::json() : nlohmann::json(a.model);
  CommandResult r;
  r.summary = summary_of(report);
  require_finite_summary(r.summary);
  r.text = text_of(res);
  if (!a.out.empty()) {
    io::write_text_atomically(a.out, report.dump(2) + "\n");
    r.summary["out"] = a.out, r.text += "\nwrote " + a.out;
  }
  if (!a.augmented.empty()) {
    io::write_text_atomically(a.augmented, discrepancy::augmented_model_to_json(res.model).dump(2) + "\n");
    r.summary["augmented_model"] = a.augmented, r.text += "\nwrote " + a.augmented;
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
  cmd->add_option("--model", a->model, "State-space model file (DESIGN.md format; continuous models are ZOH-discretised); "
                                        "default: a linear model fitted to the estimation part")
      ->check(non_empty());
  cmd->add_option("--rate", a->rate, "Sampling rate [Hz] of records without a time column")->check(finite_positive());
  auto* split = cmd->add_option("--split", a->split, "Estimation fraction of the record (the rest validates)")
                    ->check(finite_in(0, 1))->capture_default_str();
  auto* estimate = cmd->add_option("--estimate", a->estimate, "Estimation samples A:B (0-based, end exclusive)")->check(non_empty());
  auto* validate = cmd->add_option("--validate", a->validate, "Validation samples C:D (0-based, end exclusive)")->check(non_empty());
  estimate->needs(validate);
  validate->needs(estimate);
  split->excludes(estimate);
  cmd->add_option("--effects", a->effects, "Effects to consider (comma-separated; default the whole library: delay, "
                                           "extra_pole, periodic_disturbance, static_output_nonlinearity, "
                                           "static_input_nonlinearity, nonlinear_stiffness, saturation, bias, drift)")
      ->delimiter(',');
  cmd->add_option("--method", a->method, "Without --model: the linear model's estimator")
      ->check(CLI::IsMember({"n4sid", "moesp", "pem", "arx"}))->capture_default_str();
  cmd->add_option("--order", a->order, "Without --model: its order, or auto (from the singular-value gap)")
      ->check(order_value())->capture_default_str();
  cmd->add_option("--focus", a->focus, "Without --model, with --method pem: the criterion")
      ->check(CLI::IsMember({"prediction", "simulation"}))->capture_default_str();
  cmd->add_option("--max-effects", o.max_effects, "At most this many effects")->check(CLI::Range(0, 20))->capture_default_str();
  cmd->add_option("--min-improvement", o.min_improvement,
                  "An effect must cut the validation NRMSE by at least this fraction")
      ->check(finite_in(0, 0.99))->capture_default_str();
  cmd->add_option("--out", a->out, "Write the whole report (JSON, format ambstudio.discrepancy/1) to FILE")->check(non_empty());
  cmd->add_option("--augmented-model", a->augmented,
                  "Write the augmented model (JSON, format ambstudio.augmented_model/1) to FILE")
      ->check(non_empty());
  cmd->callback([a, set_action] { set_action([a] { return run_discrepancy(*a); }); });
}

}  // namespace ambstudio::cli
