#include "app/common/discrepancy_task.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "amb/simulator.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "ident/identification_data.hpp"
#include "io/atomic_file.hpp"
#include "io/json_text.hpp"

namespace ambstudio::reports {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

std::string percent(double nrmse) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100 * nrmse);
  return buf;
}

std::string errors_text(const discrepancy::ErrorMeasures& e, const std::vector<std::string>& outputs) {
  std::string t;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s NRMSE %s (RMS %.4g)", outputs[i].c_str(), percent(e.nrmse[Index(i)]).c_str(),
                  e.rms[Index(i)]);
    t += (i ? ", " : "") + std::string(buf);
  }
  return t;
}

// The linear coefficient of a stage polynomial (identity when empty), and whether terms beyond it were dropped.
double linear_term(const discrepancy::Polynomial& p, bool& dropped) {
  if (p.size() == 0) return 1.0;
  for (Index k = 1; k < p.size(); ++k) dropped = dropped || p(k) != 0;
  return p(0);
}

DiscrepancyRun run_simulator_variant(const DiscrepancyTask& task, const jobs::ProgressCallback& progress,
                                     const jobs::CancellationToken& cancel) {
  const amb::SystemParameters& system = *task.system;
  const io::TimeSeries& record = *task.record;
  require(!task.split, "split", "the simulator variant splits the record by a fraction (--split) only, not by sample ranges");
  require(task.point >= 1 && task.point <= 3, "point", std::to_string(task.point) + " is not an injection point (expected 1, 2 or 3)");
  const char* unit = task.point == 2 ? "A" : "m";
  require(task.inputs.size() == 2, "inputs",
          "the simulator variant takes the two excitation channels (x, y) in the SI units of injection point " +
              std::to_string(task.point) + " (" + unit + "), got " + std::to_string(task.inputs.size()) + " (" +
              joined(task.inputs) + ")");
  require(!task.outputs.empty(), "outputs", "name at least one recorded signal of the system");
  const std::vector<std::string> known = amb::recorded_signal_names(system);
  for (const std::string& o : task.outputs)
    require(std::find(known.begin(), known.end(), o) != known.end(), "outputs",
            "system '" + system.name + "' records no signal named '" + o + "' (it records " + joined(known) + ")");
  require(std::isfinite(task.fraction) && task.fraction > 0.1 && task.fraction < 0.9, "split",
          "the simulator variant's estimation fraction must lie in (0.1, 0.9), got " + std::to_string(task.fraction));
  require(std::abs(record.start_time) * record.sample_rate_hz < 0.5, "Data",
          "the simulator variant compares the run from the simulator's start: the record must begin at t = 0, as "
          "simulate writes it (it begins at t = " + std::to_string(record.start_time) + " s)");
  pipeline::AmbExperiment e;
  e.name = task.data_name;
  e.point = static_cast<amb::InjectionPoint>(task.point);
  e.excitation = record.columns(task.inputs);
  e.excitation_rate_hz = record.sample_rate_hz;
  for (Eigen::Index k = 0; k < e.excitation.rows(); ++k)
    for (Eigen::Index c = 0; c < 2; ++c)
      require(std::isfinite(e.excitation(k, c)), "inputs",
              "column '" + task.inputs[std::size_t(c)] + "' is not finite at sample " + std::to_string(k));
  if (!task.held_inputs && e.excitation.rows() > 1) {  // the held samples from the filtered record (see the header)
    const Eigen::Index n = e.excitation.rows();
    const MatrixXd r = e.excitation;
    e.excitation.topRows(n - 1) = 0.5 * (r.topRows(n - 1) + r.bottomRows(n - 1));
  }
  pipeline::SimulatorDiscrepancyOptions o;
  o.effects = task.options.effects;
  o.outputs = task.outputs;
  o.estimation_fraction = task.fraction;
  o.max_effects = task.options.max_effects;
  o.min_improvement = task.options.min_improvement;
  o.absolute_record = true;
  o.experiment.rate_hz = record.sample_rate_hz;
  o.progress = progress;
  o.cancel = cancel;
  o.experiment.cancel = cancel;
  if (system.dcm_self_sensing) {  // calibrated once, not in every re-simulation
    if (progress) progress(0, "calibrating DCM self-sensing");
    o.experiment.dcm = amb::calibrate_dcm(system);
  }
  DiscrepancyRun run;
  run.simulator = pipeline::simulator_discrepancy(system, e, record, o);
  run.report = pipeline::simulator_discrepancy_to_json(*run.simulator);
  run.report["data"] = task.data_name;
  run.report["system"] = task.system_name;
  run.report["point"] = task.point;
  run.report["inputs"] = task.inputs;
  run.report["held_inputs"] = task.held_inputs;
  nlohmann::json units = nlohmann::json::object();
  for (const auto* names : {&task.inputs, &task.outputs})
    for (const std::string& n : *names)
      if (!record.unit(n).empty()) units[n] = record.unit(n);
  run.report["units"] = units;
  return run;
}

}  // namespace

bool names_a_system(const std::string& model) {
  const std::vector<std::string> bundled = amb::bundled_system_names();
  if (std::find(bundled.begin(), bundled.end(), model) != bundled.end()) return true;
  try {
    const nlohmann::json j = io::parse_json_text(io::read_text_file(model), model);
    return j.is_object() && !j.contains("kind");
  } catch (const InvalidInput&) {
    return false;
  }
}

DiscrepancyRun run_discrepancy(const DiscrepancyTask& task, const jobs::ProgressCallback& progress,
                               const jobs::CancellationToken& cancel) {
  require(task.record != nullptr, "Data", "choose a data set or a simulation with a record");
  if (task.system) return run_simulator_variant(task, progress, cancel);
  const ident::IdentificationData data = ident::data_from_record(*task.record, task.inputs, task.outputs);
  const ident::DataSplit split = task.split ? *task.split : ident::split_by_fraction(data.samples(), task.fraction);
  ident::check_split(split, data.samples());
  std::optional<lti::StateSpace> model;
  if (task.model) model = *task.model;
  discrepancy::DiscrepancyOptions o = task.options;
  o.progress = progress;
  o.cancel = cancel;
  DiscrepancyRun run{discrepancy::analyse_discrepancy(data, split, model, o), {}, std::nullopt};
  run.report = discrepancy::report_to_json(run.result);
  run.report["data"] = task.data_name;
  run.report["model_file"] = task.model ? nlohmann::json(task.model_name) : nlohmann::json();
  nlohmann::json units = nlohmann::json::object();
  for (const auto* names : {&task.inputs, &task.outputs})
    for (const std::string& n : *names)
      if (!task.record->unit(n).empty()) units[n] = task.record->unit(n);
  run.report["units"] = units;
  return run;
}

nlohmann::json discrepancy_summary(nlohmann::json report) {
  for (const char* k : {"signature_before", "signature_after", "validation_traces", "augmented_model"}) report.erase(k);
  return report;
}

std::string discrepancy_text(const discrepancy::DiscrepancyResult& r) {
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

std::string simulator_discrepancy_text(const pipeline::SimulatorDiscrepancyResult& r, const std::string& system_name) {
  std::string t = "model: simulator system " + system_name + " (" + std::to_string(r.samples) + " samples, the first " +
                  std::to_string(r.estimation_samples) + " fit, the rest score)\nbaseline: " + errors_text(r.baseline, r.output_names);
  for (const discrepancy::FoundEffect& e : r.effects) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " (NRMSE × %.3g)", e.gain);
    t += "\n+ " + e.name + " at " + e.where + buf + ": " + e.params.dump();
  }
  if (r.effects.empty()) t += "\nno effect found";
  t += "\nfinal: " + errors_text(r.final, r.output_names) + "\nstopped: " + r.stop_reason + " (" +
       std::to_string(r.simulations) + " simulations)";
  return t;
}

lti::StateSpace linear_part(const discrepancy::AugmentedModel& m, std::vector<std::string>* left_out) {
  // Parallel paths (resonance, cross-coupling) are linear: they are folded in as states of the core.
  const lti::StateSpace core = discrepancy::core_with_paths(m);
  const int ni = m.num_inputs(), no = m.num_outputs();
  require(core.num_inputs() >= ni && core.num_outputs() == no, "augmented model",
          "its core's signals do not match its stages");
  std::vector<std::string> out;
  const auto input_name = [&](int j) { return core.inputs()[std::size_t(j)].name; };
  const auto output_name = [&](int i) { return core.outputs()[std::size_t(i)].name; };

  // Inputs: u_eff = E z + F u, the delay registers z⁺ = S z + G u (register j's first state takes g_j u_j).
  Index nz = 0;
  for (const auto& s : m.inputs) nz += s.delay;
  MatrixXd E = MatrixXd::Zero(ni, nz), F = MatrixXd::Zero(ni, ni), S = MatrixXd::Zero(nz, nz), G = MatrixXd::Zero(nz, ni);
  Index at = 0;
  for (int j = 0; j < ni; ++j) {
    const discrepancy::InputStage& s = m.inputs[std::size_t(j)];
    bool dropped = false;
    const double g = linear_term(s.polynomial, dropped);
    if (dropped) out.push_back(std::string("input ") + input_name(j) + ": polynomial terms above the first");
    if (s.clip.active()) out.push_back(std::string("input ") + input_name(j) + ": saturation");
    if (s.play != 0) out.push_back(std::string("input ") + input_name(j) + ": backlash");
    if (s.delay == 0) {
      F(j, j) = g;
      continue;
    }
    G(at, j) = g;
    for (int k = 1; k < s.delay; ++k) S(at + k, at + k - 1) = 1;
    E(j, at + s.delay - 1) = 1;
    at += s.delay;
  }
  for (const auto& f : m.feedback)
    out.push_back(std::string("feedback ") + discrepancy::to_string(f.function) + " of " + output_name(f.output) +
                  " (nonlinear stiffness)");

  // Outputs: y_f = P diag(a) s + (I − Λ) y_lin with a lag state s per lagged output (s⁺ = y_f), y = H y_f.
  std::vector<int> lagged;
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(no), h(no);
  for (int i = 0; i < no; ++i) {
    const discrepancy::OutputStage& s = m.outputs[std::size_t(i)];
    bool dropped = false;
    h(i) = linear_term(s.polynomial, dropped);
    const std::string name = std::string("output ") + output_name(i);
    if (dropped) out.push_back(name + ": polynomial terms above the first");
    if (s.clip.active()) out.push_back(name + ": saturation");
    if (s.bias != 0) out.push_back(name + ": bias");
    if (s.drift != 0) out.push_back(name + ": drift");
    if (!s.sinusoids.empty()) out.push_back(name + ": periodic disturbance");
    if (s.play != 0) out.push_back(name + ": hysteresis");
    if (s.gain_rate != 0) out.push_back(name + ": time-varying gain");
    if (s.lag_pole != 0) lagged.push_back(i), lambda(i) = s.lag_pole;
  }
  const Index ns = Index(lagged.size()), n = core.num_states();
  MatrixXd P = MatrixXd::Zero(no, ns);
  Eigen::VectorXd a(ns);
  for (Index l = 0; l < ns; ++l) P(lagged[std::size_t(l)], l) = 1, a(l) = lambda(lagged[std::size_t(l)]);
  const MatrixXd Bu = core.B().leftCols(ni), Du = core.D().leftCols(ni);
  const MatrixXd pass = (Eigen::VectorXd::Ones(no) - lambda).asDiagonal();  // I − Λ
  const MatrixXd H = h.asDiagonal();

  const Index N = n + nz + ns;
  MatrixXd A = MatrixXd::Zero(N, N), B = MatrixXd::Zero(N, ni), C(no, N), D(no, ni);
  A.block(0, 0, n, n) = core.A();
  A.block(0, n, n, nz) = Bu * E;
  A.block(n, n, nz, nz) = S;
  A.block(n + nz, 0, ns, n) = P.transpose() * pass * core.C();
  A.block(n + nz, n, ns, nz) = P.transpose() * pass * Du * E;
  A.block(n + nz, n + nz, ns, ns) = a.asDiagonal();
  B.topRows(n) = Bu * F;
  B.middleRows(n, nz) = G;
  B.bottomRows(ns) = P.transpose() * pass * Du * F;
  C.leftCols(n) = H * pass * core.C();
  C.middleCols(n, nz) = H * pass * Du * E;
  C.rightCols(ns) = H * P * a.asDiagonal();
  D = H * pass * Du * F;

  lti::StateSpace lin(A, B, C, D, core.Ts());
  lin.set_inputs(std::vector<lti::Signal>(core.inputs().begin(), core.inputs().begin() + ni));
  lin.set_outputs(core.outputs());
  std::vector<lti::Signal> states(core.states().begin(), core.states().end());
  for (int j = 0; j < ni; ++j)
    for (int k = 1; k <= m.inputs[std::size_t(j)].delay; ++k)
      states.push_back({input_name(j) + "_delayed_" + std::to_string(k), core.inputs()[std::size_t(j)].unit});
  for (int i : lagged) states.push_back({output_name(i) + "_lag", core.outputs()[std::size_t(i)].unit});
  lin.set_states(std::move(states));
  lin.meta = core.meta;
  std::string listing;
  for (const std::string& s : out) listing += (listing.empty() ? "" : "; ") + s;
  lin.meta["left_out"] = listing.empty() ? "nothing (the augmented model is linear)" : listing;
  if (left_out) *left_out = std::move(out);
  return lin;
}

}  // namespace ambstudio::reports
