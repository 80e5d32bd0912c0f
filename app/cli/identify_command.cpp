// `ambstudio-cli identify`: a discrete state-space model from recorded inputs and outputs (engine/ident;
// DESIGN.md command-line contract; options and summary keys in app/README.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "core/errors.hpp"
#include "ident/diagnostics.hpp"
#include "ident/identify.hpp"
#include "io/atomic_file.hpp"
#include "io/model_file.hpp"
#include "io/time_series.hpp"

namespace ambstudio::cli {
namespace {

struct IdentifyArgs {
  std::string data, validation_file, out, diagnostics, method = "n4sid", order = "auto", focus = "prediction",
      detrend = "none";
  std::vector<std::string> inputs, outputs;
  double split = 0.7, rate = 0;
  std::string estimate, validate;
  int decimate = 1, block_rows = 0;
  bool feedthrough = false;
};

// output_units: the outputs' units in the record ("" where not known), if wanted.
ident::IdentificationData read_data(const std::string& path, const IdentifyArgs& a,
                                    std::vector<std::string>* output_units = nullptr) {
  io::ReadOptions ro;
  ro.rate_hz = a.rate;
  const io::TimeSeries ts = io::read_time_series(path, ro);
  if (output_units)
    for (const auto& name : a.outputs) output_units->push_back(ts.unit(name));
  return ident::data_from_record(ts, a.inputs, a.outputs);
}

ident::Detrend detrend_of(const std::string& s) {
  return s == "mean" ? ident::Detrend::Mean : s == "linear" ? ident::Detrend::Linear : ident::Detrend::None;
}

// first_sample, if given: the sample of `d` the first prepared sample is (decimation drops filter transients).
ident::IdentificationData prepared(ident::IdentificationData d, const IdentifyArgs& a, Eigen::Index* first_sample = nullptr) {
  d = ident::decimate(d, a.decimate, first_sample);
  ident::detrend(d, detrend_of(a.detrend));
  return d;
}


std::string fits_text(const Eigen::VectorXd& f) {
  std::string t;
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.2f %%", i ? ", " : "", f(i));
    t += buf;
  }
  return t;
}

CommandResult run_identify(const IdentifyArgs& a) {
  std::vector<std::string> units;
  const ident::IdentificationData all = read_data(a.data, a, &units);
  ident::IdentificationData est, val;
  std::string est_text, val_text;
  double val_start = 0;  // time of the validation's first sample in its record [s] (a --validation file: 0)
  if (!a.validation_file.empty()) {
    est = all, val = read_data(a.validation_file, a);
    est_text = "0:" + std::to_string(all.samples()), val_text = a.validation_file;
  } else {
    const ident::DataSplit s =
        a.estimate.empty() ? ident::split_by_fraction(all.samples(), a.split)
                           : ident::DataSplit{ident::parse_sample_range(a.estimate, "--estimate"),
                                              ident::parse_sample_range(a.validate, "--validate")};
    ident::check_split(s, all.samples());
    est = all.slice(s.estimation.begin, s.estimation.end), val = all.slice(s.validation.begin, s.validation.end);
    est_text = ident::sample_range_text(s.estimation), val_text = ident::sample_range_text(s.validation);
    val_start = double(s.validation.begin) * all.Ts;
  }
  ident::IdentificationRequest r;
  r.method = ident::method_from_string(a.method);
  r.order = a.order == "auto" ? 0 : std::stoi(a.order);
  r.focus = a.focus == "simulation" ? ident::PemFocus::Simulation : ident::PemFocus::Prediction;
  r.feedthrough = a.feedthrough;
  r.block_rows = a.block_rows;
  r.progress = [](double f, const std::string& m) { show_progress(std::cerr, m, f); };
  r.cancel = polled_interrupt_token();
  Eigen::Index dropped = 0;
  const ident::IdentificationData validation = prepared(val, a, &dropped);
  val_start += double(dropped) * val.Ts;
  const ident::IdentificationResult res = ident::identify(prepared(est, a), validation, r);

  CommandResult out;
  out.summary = ident::summary_to_json(res);
  out.summary["data"] = a.data;
  out.summary["estimation"] = est_text;
  out.summary["validation"] = val_text;
  require_finite_summary(out.summary);
  std::optional<ident::IdentificationDiagnostics> diagnostics;
  if (!a.diagnostics.empty()) {
    diagnostics = ident::identification_diagnostics(res, validation, val_start);
    diagnostics->output_units = units;
    const ident::IdentificationDiagnostics& d = *diagnostics;
    out.summary["diagnostics"] = {{"file", a.diagnostics}, {"proposed_order", d.proposed_order},
                                  {"white", d.white}, {"independent", d.independent}};
  }
  lti::StateSpace model = res.model.plant;
  if (!a.out.empty()) {
    model.set_input_names(a.inputs);
    model.set_output_names(a.outputs);
    model.meta = {{"data", a.data},           {"estimation", est_text},
                  {"validation", val_text},   {"method", res.method},
                  {"order", std::to_string(res.order)},
                  {"focus", r.method == ident::Method::Pem ? a.focus : "none"},
                  {"decimate", std::to_string(a.decimate)}, {"detrend", a.detrend},
                  {"fit_percent", fits_text(res.validation.fit_percent)}, {"description", res.description}};
    out.summary["out"] = a.out;
  }
  // Both files or neither: the diagnostics' temporary is moved into place only after the model is written,
  // and removed if that fails.
  const auto write_model = [&] {
    if (!a.out.empty()) io::write_model(a.out, model);
  };
  if (diagnostics)
    io::write_atomically(a.diagnostics, [&](const std::string& temporary) {
      ident::write_diagnostics(temporary, *diagnostics);
      write_model();
    });
  else
    write_model();
  out.text = res.method + " order " + std::to_string(res.order) + (res.stable ? ", stable" : ", unstable") +
             ": validation fit " + fits_text(res.validation.fit_percent) + " (x0 estimated), " +
             fits_text(res.validation.fit_percent_zero_state) + " (x0 = 0)" + (a.out.empty() ? "" : ", wrote " + a.out) +
             (a.diagnostics.empty() ? "" : ", diagnostics " + a.diagnostics);
  return out;
}

}  // namespace

void add_identify_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<IdentifyArgs>();
  auto* cmd = app.add_subcommand("identify", "Identify a discrete state-space model from recorded inputs and outputs");
  cmd->add_option("--data", a->data, "Record (CSV or .mat) holding the inputs and outputs")->required()->check(non_empty());
  cmd->add_option("--inputs", a->inputs, "Input signals (comma-separated names)")->required()->delimiter(',');
  cmd->add_option("--outputs", a->outputs, "Output signals (comma-separated names)")->required()->delimiter(',');
  cmd->add_option("--method", a->method, "Estimator")->check(CLI::IsMember({"n4sid", "moesp", "pem", "arx"}))->capture_default_str();
  cmd->add_option("--order", a->order, "Model order, or auto (from the singular-value gap; subspace methods)")
      ->check(order_value())->capture_default_str();
  cmd->add_option("--focus", a->focus, "PEM criterion: one-step prediction error or simulation (output) error")
      ->check(CLI::IsMember({"prediction", "simulation"}))->capture_default_str();
  auto* split = cmd->add_option("--split", a->split, "Estimation fraction of the record (the rest validates)")
                    ->check(finite_in(0, 1))->capture_default_str();
  auto* estimate = cmd->add_option("--estimate", a->estimate, "Estimation samples A:B (0-based, end exclusive)")->check(non_empty());
  auto* validate = cmd->add_option("--validate", a->validate, "Validation samples C:D (0-based, end exclusive)")->check(non_empty());
  auto* validation = cmd->add_option("--validation", a->validation_file, "Validation record (the whole --data estimates)")
                         ->check(non_empty());
  estimate->needs(validate);
  validate->needs(estimate);
  split->excludes(estimate)->excludes(validation);
  validation->excludes(estimate);
  cmd->add_option("--decimate", a->decimate, "Decimation factor applied to each part (anti-alias FIR)")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--rate", a->rate, "Sampling rate [Hz] of records without a time column")->check(finite_positive());
  cmd->add_option("--detrend", a->detrend, "Remove the mean or a line from every signal (default none, section 3.4)")
      ->check(CLI::IsMember({"none", "mean", "linear"}))->capture_default_str();
  cmd->add_flag("--feedthrough", a->feedthrough, "Estimate a direct feedthrough D (default D = 0)");
  cmd->add_option("--block-rows", a->block_rows, "Subspace block rows (default max(order + 1, 10))")->check(CLI::Range(2, 500));
  cmd->add_option("--out", a->out, "Model file (JSON, DESIGN.md \"File formats\") with provenance in meta")->check(non_empty());
  cmd->add_option("--diagnostics", a->diagnostics,
                  "Diagnostics file (JSON, format ambstudio.ident/1): singular values, fits, measured and model output, "
                  "residual correlations; for figure singular-values|compare|residuals")
      ->check(non_empty());
  cmd->callback([a, set_action] { set_action([a] { return run_identify(*a); }); });
}

}  // namespace ambstudio::cli
