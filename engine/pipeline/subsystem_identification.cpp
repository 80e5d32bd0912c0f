#include "pipeline/subsystem_identification.hpp"

#include <cmath>
#include <limits>
#include <numeric>

#include "amb/position_controller.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "lti/analysis.hpp"
#include "lti/simulate.hpp"
#include "pipeline/amb_loop_model.hpp"
#include "signals/excitation.hpp"
#include "stats/fit_measures.hpp"

namespace ambstudio::pipeline {
namespace {

using Strings = std::vector<std::string>;

/// The system's own PID as an LTI block (the loop the chain closes).
lti::StateSpace system_pid(const amb::SystemParameters& s) { return amb::pid_state_space(s.kp, s.ki, s.kd, 1.0 / s.control_frequency); }

signals::Timing timing(double duration, double rate) {
  signals::Timing t;
  t.duration = duration, t.rate_hz = rate;
  return t;
}

void check_options(const AmbIdentificationOptions& o) {
  const std::vector<std::pair<const char*, double>> positive = {
      {"square_amplitude_a", o.square_amplitude_a}, {"square_frequency_hz", o.square_frequency_hz},
      {"multisine_f0_hz", o.multisine_f0_hz},       {"estimation_duration_s", o.estimation_duration_s},
      {"a_amplitude_m", o.a_amplitude_m},           {"b_amplitude_m", o.b_amplitude_m},
      {"b_frequency_hz", o.b_frequency_hz},         {"c_amplitude_m", o.c_amplitude_m},
      {"validation_duration_s", o.validation_duration_s}};
  for (const auto& [name, v] : positive) require(std::isfinite(v) && v > 0, name, "expected a positive number, got " + format_number(v));
  require(std::isfinite(o.multisine_amplitude_a) && o.multisine_amplitude_a >= 0, "multisine_amplitude_a",
          "expected a number ≥ 0 (0 = the square orbit alone)");
  require(std::isfinite(o.multisine_f1_hz) && o.multisine_f1_hz > o.multisine_f0_hz, "multisine_f1_hz",
          "expected a band top above multisine_f0_hz");
  require(o.estimation_fraction > 0 && o.estimation_fraction < 1, "estimation_fraction", "expected a share in (0, 1)");
  require(std::isfinite(o.selection_tolerance_percent) && o.selection_tolerance_percent >= 0, "selection_tolerance_percent",
          "expected a number of percentage points ≥ 0, got " + format_number(o.selection_tolerance_percent));
}

SubsystemFit fit_subsystem(const std::string& name, const Strings& inputs, const Strings& outputs, const SubsystemSettings& s,
                           const io::TimeSeries& record, double fraction, const jobs::CancellationToken& cancel) {
  // Metres (1e-5) beside amperes (0.1): the estimators scale the signals to unit spread themselves
  // (ident/signal_scaling.hpp) and return the model in these units.
  const ident::IdentificationData all = ident::data_from_record(record, inputs, outputs);
  const ident::DataSplit split = ident::split_by_fraction(all.samples(), fraction);
  ident::IdentificationRequest q;
  q.method = s.method, q.focus = s.focus, q.order = s.orders.at(0), q.cancel = cancel;
  SubsystemFit f{name, inputs, outputs, s,
                 ident::identify(all.slice(split.estimation.begin, split.estimation.end),
                                 all.slice(split.validation.begin, split.validation.end), q)};
  lti::StateSpace& m = f.result.model.plant;
  m.set_input_names(inputs);
  m.set_output_names(outputs);
  m.meta["subsystem"] = name;
  m.meta["method"] = f.result.method;
  m.meta["focus"] = ident::to_string(s.focus);
  m.meta["estimation_samples"] = ident::sample_range_text(split.estimation);
  m.meta["validation_samples"] = ident::sample_range_text(split.validation);
  m.meta["description"] = f.result.description;
  m.meta["order"] = std::to_string(f.result.order);
  std::string fits;
  for (Eigen::Index k = 0; k < f.result.validation.fit_percent.size(); ++k)
    fits += (k ? ", " : "") + format_number(f.result.validation.fit_percent(k)) + " %";
  m.meta["fit_percent"] = fits;  // on the held-out part, x0 estimated (simulation, or one-step prediction if unstable)
  m.meta["data"] = "identify-amb estimation experiment (simulated)";
  return f;
}

ClosedLoopCheck check_loop(const amb::SystemParameters& system, const lti::StateSpace& loop, bool stable, const AmbExperiment& e,
                           const ExperimentOptions& eo) {
  ClosedLoopCheck c;
  c.name = e.name, c.description = e.description;
  ExperimentOptions o = eo;
  o.signals = {"ref_x", "ref_y", "x", "y"};
  const ExperimentRecord run = run_experiment(system, e, o);
  c.levitated = run.summary.levitated;
  if (!c.levitated) {
    c.delevitation_time = run.summary.delevitation_time - eo.settle_s;
    return c;
  }
  const io::TimeSeries& r = run.deviations;
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(r.samples(), 4);
  u.leftCols(2) = r.columns({"ref_x", "ref_y"});  // the references as recorded: the same anti-alias filter as x, y
  const Eigen::MatrixXd model = lti::lsim(loop, u).y;
  const Eigen::MatrixXd measured = r.columns({"x", "y"});
  if (!stable) return c;  // an unstable loop's response grows without bound: no R²
  c.r2_x = 100 * stats::r_squared(measured.col(0), model.col(0));
  c.r2_y = 100 * stats::r_squared(measured.col(1), model.col(1));
  c.record = io::layout_of({"ref_x", "ref_y", "x", "y", "x_model", "y_model"}, {"m", "m", "m", "m", "m", "m"}, r.sample_rate_hz);
  c.record.start_time = r.start_time;
  c.record.values.resize(r.samples(), 6);
  c.record.values << u.leftCols(2), measured, model;
  return c;
}

struct Subsystem {
  std::string name, label;
  Strings inputs, outputs;
  SubsystemSettings settings;
};

std::vector<Subsystem> subsystems_of(bool self_sensing, const AmbIdentificationOptions& o) {
  const Strings coils = {"i1", "i2", "i3", "i4"};
  if (!self_sensing) return {{"plant", "plant (amplifiers included)", {"u_x", "u_y"}, {"x", "y"}, o.plant}};
  return {{"amplifier", "power amplifier", o.amplifier_position_inputs ? Strings{"u_x", "u_y", "x", "y"} : Strings{"u_x", "u_y"},
           coils, o.amplifier},
          {"plant", "AMB plant", coils, {"x", "y"}, o.plant},
          {"self_sensing", "DCM self-sensing module", o.self_sensing_position_input ? Strings{"i1", "y"} : Strings{"i1"},
           {"y_dcm"}, o.self_sensing}};
}

/// One model per candidate order; an order the estimator refuses (too high for the data, singular) is noted
/// and skipped, and only when every order fails is the last failure thrown.
std::vector<SubsystemFit> fit_candidates(const Subsystem& s, const io::TimeSeries& record, const AmbIdentificationOptions& o,
                                         std::vector<std::string>& rejected) {
  require(!s.settings.orders.empty(), s.name + " orders", "expected at least one candidate order");
  std::vector<SubsystemFit> fits;
  for (std::size_t k = 0; k < s.settings.orders.size(); ++k) {
    SubsystemSettings one = s.settings;
    one.orders = {s.settings.orders[k]};
    require(one.orders[0] >= 1, s.name + " orders", "expected orders ≥ 1, got " + std::to_string(one.orders[0]));
    try {
      fits.push_back(fit_subsystem(s.name, s.inputs, s.outputs, one, record, o.estimation_fraction, o.cancel));
    } catch (const Cancelled&) {
      throw;
    } catch (const std::runtime_error& e) {  // InvalidInput (order too high for the data) or NumericalFailure
      if (fits.empty() && k + 1 == s.settings.orders.size()) throw;
      rejected.push_back(s.name + " order " + std::to_string(one.orders[0]) + ": " + e.what());
    }
  }
  return fits;
}

/// The estimation experiment's point-2 injection as the record sees it: r2 = u − K e with e = −(x, measured y)
/// (no reference at point 2), the PID being exactly LTI at the record's rate.
Eigen::MatrixXd loop_inputs_of_estimation(const lti::StateSpace& pid, const io::TimeSeries& record, bool self_sensing) {
  Eigen::MatrixXd e(record.samples(), 2);
  e << -record.signal("x"), -record.signal(self_sensing ? "y_dcm" : "y");
  Eigen::MatrixXd u(record.samples(), 4);
  u << record.columns({"ref_x", "ref_y"}), record.columns({"u_x", "u_y"}) - lti::lsim(pid, e).y;
  return u;
}

std::vector<const SubsystemFit*> selected_fits(const AmbIdentificationResult& r) {
  std::vector<const SubsystemFit*> f;
  for (const auto& s : r.subsystems) f.push_back(&s);
  return f;
}

/// The loop's models from one fit per subsystem (amplifier, plant, DCM; or the sensed bearing's plant).
AmbLoopModels models_of(const lti::StateSpace& pid, const std::vector<const SubsystemFit*>& fits) {
  if (fits.size() == 1) return {pid, std::nullopt, fits[0]->result.model.plant, std::nullopt};
  return {pid, fits[0]->result.model.plant, fits[1]->result.model.plant, fits[2]->result.model.plant};
}

/// Closes the loop for every combination of candidates and keeps a stable one by the R² (3.7) of x and y on the
/// estimation experiment (section 5.1.2: the combination is chosen by the closed loop's simulation
/// performance; the validation signals a, b, c stay unseen): the fewest states among those within
/// `tolerance` percentage points of the best R², then the higher R².
void select_loop(const lti::StateSpace& pid, const std::vector<std::vector<SubsystemFit>>& fits, const io::TimeSeries& record,
                 double tolerance, AmbIdentificationResult& r) {
  const Eigen::MatrixXd u = loop_inputs_of_estimation(pid, record, r.self_sensing);
  const Eigen::MatrixXd measured = record.columns({"x", "y"});
  std::vector<std::size_t> pick(fits.size(), 0);
  struct Stable {
    std::vector<std::size_t> pick;
    int states;
    double r2;
    lti::StateSpace loop;
  };
  std::vector<Stable> stable;
  for (;;) {
    CandidateLoop c;
    std::vector<const SubsystemFit*> picked;
    for (std::size_t k = 0; k < fits.size(); ++k) picked.push_back(&fits[k][pick[k]]), c.orders.push_back(picked[k]->result.order);
    try {
      const lti::StateSpace loop = close_amb_loop(models_of(pid, picked));
      c.stable = lti::is_stable(loop);
      if (c.stable) {
        c.r2 = 100 * stats::r_squared(measured, lti::lsim(loop, u).y);
        stable.push_back({pick, std::accumulate(c.orders.begin(), c.orders.end(), 0), *c.r2, loop});
      }
    } catch (const NumericalFailure& e) {
      c.note = e.what();
    }
    r.candidates.push_back(c);
    std::size_t k = 0;  // the next combination (an odometer over the candidate lists)
    while (k < pick.size() && ++pick[k] == fits[k].size()) pick[k++] = 0;
    if (k == pick.size()) break;
  }
  r.stable = !stable.empty();
  std::vector<std::size_t> best(fits.size(), 0);  // no stable loop: report the first candidates' (unstable) loop
  if (r.stable) {
    double best_r2 = -std::numeric_limits<double>::infinity();
    for (const Stable& c : stable) best_r2 = std::max(best_r2, c.r2);
    const Stable* kept = nullptr;
    for (const Stable& c : stable)
      if (c.r2 >= best_r2 - tolerance && (!kept || c.states < kept->states || (c.states == kept->states && c.r2 > kept->r2)))
        kept = &c;
    best = kept->pick;
    r.closed_loop = kept->loop;
  }
  for (std::size_t k = 0; k < fits.size(); ++k) r.subsystems.push_back(fits[k][best[k]]);
  if (!r.stable) r.closed_loop = close_amb_loop(models_of(pid, selected_fits(r)));
}

nlohmann::json optional_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

}  // namespace

AmbIdentificationResult identify_amb(const amb::SystemParameters& system, const AmbIdentificationOptions& o) {
  check_options(o);
  require(system.controller == "pid", "system '" + system.name + "'",
          "identify-amb closes the loop with the system's PID; this system uses the controller '" + system.controller + "'");
  const double rate = o.experiment.rate_hz;
  require(std::abs(rate * 1.0 / system.control_frequency - 1) < 1e-9, "rate",
          "the record must be at the control frequency " + format_number(system.control_frequency) +
              " Hz, where the PID is an exact LTI block (got " + format_number(rate) + " Hz)");
  const auto report = [&](double f, const std::string& m) {
    o.cancel.throw_if_cancelled();
    if (o.progress) o.progress(f, m);
  };
  AmbIdentificationResult r;
  r.self_sensing = system.dcm_self_sensing;
  ExperimentOptions eo = o.experiment;
  eo.cancel = o.cancel;
  if (r.self_sensing && !eo.dcm) {
    report(0, "calibrating DCM self-sensing");
    eo.dcm = amb::calibrate_dcm(system);
  }

  report(0.1, "estimation experiment");
  const signals::Timing est_t = timing(o.estimation_duration_s, rate);
  AmbExperiment est{"estimation",
                    "square orbit " + format_number(o.square_amplitude_a) + " A at " + format_number(o.square_frequency_hz) +
                        " Hz + random-phase multisine " + format_number(o.multisine_amplitude_a) + " A, " + format_number(o.multisine_f0_hz) +
                        "–" + format_number(o.multisine_f1_hz) + " Hz, at point 2",
                    amb::InjectionPoint::ControllerOutput, square_orbit(o.square_amplitude_a, o.square_frequency_hz, est_t), rate};
  if (o.multisine_amplitude_a > 0)
    est.excitation += multisine_pair(o.multisine_amplitude_a, o.multisine_f0_hz, o.multisine_f1_hz, est_t, o.seed);
  eo.signals = {"ref_x", "ref_y", "u_x", "u_y", "x", "y"};
  if (r.self_sensing) eo.signals.insert(eo.signals.end(), {"i1", "i2", "i3", "i4", "y_dcm"});
  const ExperimentRecord run = run_experiment(system, est, eo);
  require(run.summary.levitated, "estimation experiment",
          "the rotor delevitated at " + format_number(run.summary.delevitation_time - eo.settle_s) +
              " s into the excitation: lower the square orbit's or the multisine's amplitude");
  r.operating_point_names = run.deviations.names;
  r.operating_point = run.operating_point;

  const lti::StateSpace pid = system_pid(system);
  const std::vector<Subsystem> parts = subsystems_of(r.self_sensing, o);
  std::vector<std::vector<SubsystemFit>> fits;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    report(0.3 + 0.3 * static_cast<double>(k) / static_cast<double>(parts.size()), "identifying the " + parts[k].label);
    fits.push_back(fit_candidates(parts[k], run.deviations, o, r.rejected_fits));
  }
  report(0.6, "selecting the models by their closed loop");
  select_loop(pid, fits, run.deviations, o.selection_tolerance_percent, r);
  const signals::Timing val_t = timing(o.validation_duration_s, rate);
  signals::RectangularOptions stroke;
  stroke.amplitude = o.b_amplitude_m, stroke.frequency_hz = o.b_frequency_hz, stroke.timing = val_t;
  const Eigen::VectorXd b = signals::rectangular(stroke).values.col(0);
  const std::vector<AmbExperiment> checks = {
      {"a", "square orbit " + format_number(o.a_amplitude_m) + " m at " + format_number(o.square_frequency_hz) + " Hz at point 1",
       amb::InjectionPoint::Reference, square_orbit(o.a_amplitude_m, o.square_frequency_hz, val_t), rate},
      {"b", "rectangular wave " + format_number(o.b_amplitude_m) + " m at " + format_number(o.b_frequency_hz) + " Hz on x and y in phase at point 1",
       amb::InjectionPoint::Reference, (Eigen::MatrixXd(b.size(), 2) << b, b).finished(), rate},
      {"c", "random-phase multisine " + format_number(o.c_amplitude_m) + " m, 5–46 Hz, at point 1", amb::InjectionPoint::Reference,
       multisine_pair(o.c_amplitude_m, 5, 46, val_t, o.seed + 2), rate}};
  for (std::size_t k = 0; k < checks.size(); ++k) {
    report(0.7 + 0.1 * static_cast<double>(k), "closed-loop check (" + checks[k].name + ")");
    r.checks.push_back(check_loop(system, r.closed_loop, r.stable, checks[k], eo));
  }
  report(1, "done");
  r.description = std::string(r.self_sensing ? "self-sensing" : "sensed") + " AMB '" + system.name + "': " + est.description +
                  ", " + format_number(o.estimation_duration_s) + " s at " + format_number(rate) + " Hz; subsystems on the first " +
                  format_number(100 * o.estimation_fraction) + " % of the record; the loop closed with the system's PID";
  return r;
}

AmbLoopModels loop_models(const AmbIdentificationResult& r, const amb::SystemParameters& system) {
  require(r.subsystems.size() == (r.self_sensing ? 3u : 1u), "loop models", "expected the chain's selected subsystems");
  return models_of(system_pid(system), selected_fits(r));
}

nlohmann::json summary_to_json(const AmbIdentificationResult& r) {
  nlohmann::json j;
  j["self_sensing"] = r.self_sensing;
  j["stable"] = r.stable;
  nlohmann::json selected = nlohmann::json::object(), candidates = nlohmann::json::array();
  std::vector<int> selected_orders;
  for (const auto& s : r.subsystems) selected[s.name] = s.result.order, selected_orders.push_back(s.result.order);
  j["selected_orders"] = selected;
  std::optional<double> estimation_r2;  // the selected combination's
  for (const auto& c : r.candidates) {
    candidates.push_back({{"orders", c.orders}, {"stable", c.stable}, {"r2", optional_json(c.r2)}});
    if (c.orders == selected_orders && c.r2) estimation_r2 = c.r2;
  }
  j["estimation_r2"] = optional_json(estimation_r2);
  j["candidates"] = candidates;
  j["rejected_fits"] = r.rejected_fits;
  nlohmann::json poles = nlohmann::json::array();
  for (const auto& p : lti::poles(r.closed_loop)) poles.push_back({p.real(), p.imag()});
  j["closed_loop_poles"] = poles;
  nlohmann::json r2 = nlohmann::json::object(), checks = nlohmann::json::array();
  for (const auto& c : r.checks) {
    r2[c.name] = {{"x", optional_json(c.r2_x)}, {"y", optional_json(c.r2_y)}};
    checks.push_back({{"name", c.name}, {"description", c.description}, {"levitated", c.levitated},
                      {"delevitation_time", c.levitated ? nlohmann::json(nullptr) : nlohmann::json(c.delevitation_time)}});
  }
  j["closed_loop_r2"] = r2;
  j["checks"] = checks;
  nlohmann::json subsystems = nlohmann::json::array();
  for (const auto& s : r.subsystems) {
    nlohmann::json f = ident::summary_to_json(s.result);
    f["name"] = s.name, f["inputs"] = s.inputs, f["outputs"] = s.outputs;
    f["focus"] = s.settings.method == ident::Method::Pem ? nlohmann::json(ident::to_string(s.settings.focus)) : nlohmann::json(nullptr);
    subsystems.push_back(f);
  }
  j["subsystems"] = subsystems;
  nlohmann::json op = nlohmann::json::object();
  for (std::size_t k = 0; k < r.operating_point_names.size(); ++k) op[r.operating_point_names[k]] = r.operating_point(static_cast<Eigen::Index>(k));
  j["operating_point"] = op;
  j["description"] = r.description;
  return j;
}

}  // namespace ambstudio::pipeline
