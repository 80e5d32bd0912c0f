// `ambstudio-cli diagnose`: is a recorded input/output pair LTI? (engine/ident/data_diagnosis.hpp, reference
// section 3.1; DESIGN.md command-line contract; options and summary keys in app/README.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "core/errors.hpp"
#include "ident/data_diagnosis.hpp"
#include "io/atomic_file.hpp"
#include "io/model_file.hpp"
#include "io/time_series.hpp"

namespace ambstudio::cli {
namespace {

struct DiagnoseArgs {
  std::string data, model, out;
  std::vector<std::string> inputs, outputs;
  double rate = 0;
  bool robust = false;
  ident::DiagnosisOptions options;
  Eigen::Index window = 0;
};

std::string number(double v, const char* format = "%.4g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string yes_no(bool b) { return b ? "yes" : "no"; }

std::string text_of(const ident::DataDiagnosis& d) {
  std::string t = "stationary: ";
  t += yes_no(d.stationary);
  t += " (run test ";
  t += d.signals_stationary ? "accepts every signal" : "rejects a signal";
  t += ", windowed gain ";
  t += d.gain_steady ? "steady" : "not steady";
  t += ")\nlinear: ";
  if (!d.linearity.measured) {
    t += "not measured (";
    t += d.linearity.reason;
    t += ")";
    return t;
  }
  t += yes_no(d.linear);
  t += " (R2 ";
  t += number(d.linearity.r2_all);
  t += ", gain measure";
  for (Eigen::Index i = 0; i < d.linearity.gain_measure.size(); ++i) {
    t += " ";
    t += number(d.linearity.gain_measure(i));
  }
  t += "; model ";
  t += d.linearity.description;
  t += ")";
  for (const ident::SignalStationarity& s : d.signals) {
    t += "\n  ";
    t += s.name;
    t += ": ";
    t += std::to_string(s.test.votes_stationary);
    t += " of 4 moments stationary";
  }
  return t;
}

CommandResult run_diagnose(const DiagnoseArgs& a) {
  io::ReadOptions ro;
  ro.rate_hz = a.rate;
  const io::TimeSeries ts = io::read_time_series(a.data, ro);
  const ident::IdentificationData data = ident::data_from_record(ts, a.inputs, a.outputs);
  std::optional<lti::StateSpace> model;
  if (!a.model.empty()) model = io::read_model(a.model);
  ident::DiagnosisOptions o = a.options;
  o.window = a.window;
  o.run_test.kind = a.robust ? stats::MomentKind::Robust : stats::MomentKind::Classical;
  o.progress = [](double f, const std::string& m) { show_progress(std::cerr, m, f); };
  o.cancel = polled_interrupt_token();
  const ident::DataDiagnosis d = ident::diagnose(data, model, o);

  CommandResult r;
  r.summary = ident::diagnosis_to_json(d);
  r.summary["data"] = a.data;
  r.summary["model_file"] = a.model.empty() ? nlohmann::json() : nlohmann::json(a.model);
  require_finite_summary(r.summary);
  if (!a.out.empty()) {
    io::write_text_atomically(a.out, r.summary.dump(2) + "\n");
    r.summary["out"] = a.out;
  }
  r.text = text_of(d);
  if (!a.out.empty()) r.text += "\nwrote " + a.out;
  return r;
}

}  // namespace

void add_diagnose_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<DiagnoseArgs>();
  ident::DiagnosisOptions& o = a->options;
  auto* cmd = app.add_subcommand("diagnose", "Is this data LTI? Run test, R2 and gain measures of a record (section 3.1)");
  cmd->add_option("--data", a->data, "Record (CSV or .mat) holding the inputs and outputs")->required()->check(non_empty());
  cmd->add_option("--inputs", a->inputs, "Input signals (comma-separated names)")->required()->delimiter(',');
  cmd->add_option("--outputs", a->outputs, "Output signals (comma-separated names)")->required()->delimiter(',');
  cmd->add_option("--model", a->model, "LTI model file (DESIGN.md format) for R2 (3.7) and the gain measure (3.8); "
                                        "default: an N4SID model fitted to the first part of the record")
      ->check(non_empty());
  cmd->add_option("--rate", a->rate, "Sampling rate [Hz] of records without a time column")->check(finite_positive());
  cmd->add_option("--window", a->window, "Samples per window of the windowed gain (3.9) (default: the run test's segment)")
      ->check(CLI::Range(Eigen::Index(8), Eigen::Index(1) << 40));
  cmd->add_option("--segments", o.run_test.segments, "Run-test segments (even)")->check(CLI::Range(4, 100000))->capture_default_str();
  cmd->add_option("--significance", o.run_test.significance, "Run-test significance level")
      ->check(finite_in(1e-6, 0.5))->capture_default_str();
  cmd->add_flag("--robust", a->robust, "Robust moments (median, IQR, Bowley, Moors; table 3.1) instead of the classical ones");
  cmd->add_option("--min-r2", o.min_r2, "Linear verdict: R2 (3.7) at least this")->check(finite_in(-1e6, 1))->capture_default_str();
  cmd->add_option("--gain-tolerance", o.gain_tolerance, "Linear verdict: every gain measure (3.8) within [1/(1+tol), 1+tol]")
      ->check(finite_positive())->capture_default_str();
  cmd->add_option("--estimation", o.estimation_fraction, "Without --model: the fraction of the record the model is fitted on")
      ->check(finite_in(0.05, 0.95))->capture_default_str();
  cmd->add_option("--out", a->out, "Write the report (JSON, format ambstudio.diagnosis/1) to FILE")->check(non_empty());
  cmd->callback([a, set_action] { set_action([a] { return run_diagnose(*a); }); });
}

}  // namespace ambstudio::cli
