#include "pipeline/simulator_discrepancy.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::pipeline {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

/// One undeclared-effect key of the simulator as a hypothesis: the value searched, in [lower, upper] (on a
/// log scale if `log_scale`), and how it is set on the system.
struct SimulatorEffect {
  std::string name, key, unit;
  double lower = 0, upper = 0;
  bool log_scale = false;
  bool whole_samples = false;  ///< a delay of whole control periods: a grid, not a search
  std::function<void(amb::SystemParameters&, double)> apply;
  /// Two keys, `key` + "_x" and + "_y", each searched in turn over [lower, upper] × the model's nominal air gap.
  bool planar = false;
};

std::vector<SimulatorEffect> library() {
  using P = amb::SystemParameters;
  return {
      {"sensor_delay", "sensor_delay", "s", 1, 5, false, true, [](P& p, double v) { p.sensor_delay = v; }, false},
      {"sensor_gain_error", "sensor_gain_error", "1", -0.5, 0.5, false, false, [](P& p, double v) { p.sensor_gain_error = v; }, false},
      // The rotation speed is the residual's strongest peak that the excitation does not explain (set below).
      {"imbalance", "imbalance_force", "N", 1e-3, 1e3, true, false, [](P& p, double v) { p.imbalance_force = v; }, false},
      {"amplifier_dead_time", "amplifier_dead_time", "s", 1e-8, 2e-5, true, false, [](P& p, double v) { p.amplifier_dead_time = v; }, false},
      {"eddy_currents", "eddy_resistance", "ohm", 0.1, 1e5, true, false,
       [](P& p, double v) { p.eddy_currents = true, p.eddy_resistance = v; }, false},
      {"hysteresis", "coercive_field", "A/m", 1, 1e4, true, false, [](P& p, double v) { p.hysteresis = true, p.coercive_field = v; }, false},
      // ±a quarter of the nominal gap per axis (the bundled sensed bearing: ±162 µm; validate allows |m| up to
      // the gap less the retainer clearance, 400 µm there). Plausible only from a residual mean (see below).
      {"misalignment", "misalignment", "m", -0.25, 0.25, false, false, nullptr, true},
  };
}

/// The run of `experiment` from the simulator's start, as `simulate` records it: the excitation from t = 0
/// at its point on x and y, no lead-in, absolute values at options.rate_hz.
io::TimeSeries absolute_run(const amb::SystemParameters& system, const AmbExperiment& experiment,
                            const ExperimentOptions& options, bool& levitated) {
  amb::TimeSeriesSink sink;
  levitated = amb::simulate(system, injection_options(experiment.excitation, experiment, options), sink).levitated;
  return sink.take_record();
}

struct Problem {
  const AmbExperiment& experiment;
  MatrixXd y;  ///< measured outputs, samples × outputs
  Index split = 0;
  ExperimentOptions options;
  Eigen::VectorXd sigma;  ///< spread of each measured output over the estimation samples
  int simulations = 0;
  bool absolute = false;

  /// The model's outputs for the experiment (nullopt if it delevitates or fails).
  std::optional<MatrixXd> simulate(const amb::SystemParameters& system) {
    ++simulations;
    try {
      if (absolute) {
        bool levitated = false;
        io::TimeSeries r = absolute_run(system, experiment, options, levitated);
        if (!levitated || r.samples() != y.rows()) return std::nullopt;
        return std::move(r.values);
      }
      const ExperimentRecord r = run_experiment(system, experiment, options);
      if (!r.summary.levitated || r.deviations.samples() != y.rows()) return std::nullopt;
      return r.deviations.values;
    } catch (const NumericalFailure&) {
      return std::nullopt;
    }
  }
  double cost(const amb::SystemParameters& system) {
    const std::optional<MatrixXd> m = simulate(system);
    if (!m) return std::numeric_limits<double>::infinity();
    double c = 0;
    for (Index i = 0; i < y.cols(); ++i) c += (y.col(i).head(split) - m->col(i).head(split)).squaredNorm() / (sigma[i] * sigma[i]);
    return c;
  }
};

/// Golden-section search of f on [a, b] with `evaluations` calls; the best point seen.
double golden_section(const std::function<double(double)>& f, double a, double b, int evaluations) {
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - g * (b - a), d = a + g * (b - a), fc = f(c), fd = f(d);
  for (int k = 2; k < evaluations; ++k) {
    if (fc < fd) b = d, d = c, fd = fc, c = b - g * (b - a), fc = f(c);
    else a = c, c = d, fc = fd, d = a + g * (b - a), fd = f(d);
  }
  return fc < fd ? c : d;
}

discrepancy::Evidence evidence_of(const SimulatorEffect& e, const discrepancy::ResidualSignature& s) {
  discrepancy::Evidence ev;
  for (const discrepancy::OutputSignature& o : s.outputs) {
    ev.findings.push_back("residual of " + o.output + (o.white ? " white" : " not white") + " (portmanteau " +
                          format_number(o.portmanteau, 3) + ", 99 % threshold " + format_number(o.portmanteau_threshold, 3) + ")");
    for (const discrepancy::InputCorrelation& c : o.inputs)
      ev.findings.push_back("peak cross-correlation with " + c.input + " " + format_number(c.peak, 3) + " at lag " +
                            std::to_string(c.lag) + " (band ±" + format_number(c.band, 3) + ")");
    if (e.name == "imbalance")
      for (const discrepancy::SpectralPeak& p : o.peaks)
        if (!p.input_coherent)
          ev.findings.push_back("spectral peak of " + o.output + " at " + format_number(p.frequency_hz, 5) + " Hz, " +
                                format_number(10 * std::log10(p.ratio), 3) + " dB, coherence " + format_number(p.coherence, 2));
  }
  ev.plausible = !s.explained();
  if (e.planar) {  // an offset of the magnetic centre shows as a mean (the operating point moves)
    bool offset = false;
    for (const discrepancy::OutputSignature& o : s.outputs) {
      const bool significant = std::abs(o.mean_z) >= s.significance_z;
      offset = offset || significant;
      ev.findings.push_back("residual mean of " + o.output + " " + format_number(o.mean, 4) + " (z " +
                            format_number(o.mean_z, 3) + (significant ? ", significant" : ", not significant") + " at " +
                            format_number(s.significance_z, 3) + ")");
    }
    ev.plausible = ev.plausible && offset;
  }
  return ev;
}

/// The strongest peak of any output that the excitation does not explain, 0 if none.
double disturbance_frequency(const discrepancy::ResidualSignature& s) {
  double f = 0, best = 0;
  for (const discrepancy::OutputSignature& o : s.outputs)
    for (const discrepancy::SpectralPeak& p : o.peaks)
      if (!p.input_coherent && p.ratio > best) best = p.ratio, f = p.frequency_hz;
  return f;
}

/// The frequency near `f0` (± one PSD bin) of the sinusoid that best fits the residual's estimation samples
/// (least squares a cos + b sin on a grid of 1/20 of the record's resolution): a PSD bin is far too coarse for
/// a force whose phase must hold over the whole record. No simulation is needed for it.
double refined_frequency(const MatrixXd& residual, Index samples, double f0, const SimulatorDiscrepancyOptions& o) {
  const double fs = o.experiment.rate_hz, bin = fs / static_cast<double>(std::min<Index>(o.signature.psd_segment, samples / 4));
  const double step = fs / static_cast<double>(samples) / 20;
  double best = f0, best_power = -1;
  for (double f = f0 - bin; f <= f0 + bin; f += step) {
    Eigen::MatrixXd X(samples, 2);
    for (Index k = 0; k < samples; ++k) X(k, 0) = std::cos(2 * M_PI * f * k / fs), X(k, 1) = std::sin(2 * M_PI * f * k / fs);
    const Eigen::MatrixXd coef = X.colPivHouseholderQr().solve(residual.topRows(samples));
    const double power = (X * coef).squaredNorm();
    if (power > best_power) best_power = power, best = f;
  }
  return best;
}

}  // namespace

std::vector<std::string> simulator_effect_names() {
  std::vector<std::string> n;
  for (const SimulatorEffect& e : library()) n.push_back(e.name);
  return n;
}

SimulatorDiscrepancyResult simulator_discrepancy(const amb::SystemParameters& model, const AmbExperiment& experiment,
                                                 const io::TimeSeries& measured, const SimulatorDiscrepancyOptions& o) {
  std::vector<SimulatorEffect> effects;
  for (const SimulatorEffect& e : library())
    if (o.effects.empty() || std::find(o.effects.begin(), o.effects.end(), e.name) != o.effects.end()) effects.push_back(e);
  for (const std::string& n : o.effects)
    if (std::none_of(effects.begin(), effects.end(), [&n](const SimulatorEffect& e) { return e.name == n; })) {
      std::string known;
      for (const std::string& k : simulator_effect_names()) known += (known.empty() ? "" : ", ") + k;
      throw InvalidInput("effects: unknown simulator effect '" + n + "' (known: " + known + ")");
    }
  require(o.estimation_fraction > 0.1 && o.estimation_fraction < 0.9, "options", "estimation_fraction in (0.1, 0.9) expected");
  Problem pr{experiment, measured.columns(o.outputs), 0, o.experiment, {}, 0, o.absolute_record};
  require(pr.y.allFinite(), "measured record", "NaN or Inf in the outputs");
  pr.options.signals = o.outputs;
  pr.options.cancel = o.cancel;
  pr.split = static_cast<Index>(o.estimation_fraction * static_cast<double>(pr.y.rows()));
  pr.sigma = (pr.y.topRows(pr.split).rowwise() - pr.y.topRows(pr.split).colwise().mean()).colwise().norm() /
             std::sqrt(static_cast<double>(pr.split));
  pr.sigma = pr.sigma.cwiseMax(1e-300);

  SimulatorDiscrepancyResult r;
  r.output_names = o.outputs, r.samples = pr.y.rows(), r.estimation_samples = pr.split, r.absolute_record = o.absolute_record;
  const Index nv = pr.y.rows() - pr.split;
  const auto progress = [&o](double f, const std::string& what) {
    o.cancel.throw_if_cancelled();
    if (o.progress) o.progress(f, what);
  };
  progress(0, "simulating the model");
  amb::SystemParameters current = model;
  const std::optional<MatrixXd> first = pr.simulate(current);
  if (!first) throw NumericalFailure("the model delevitates (or fails) on the experiment's excitation: nothing to compare");
  const auto validation_errors = [&](const MatrixXd& m) {
    return discrepancy::error_measures(pr.y.bottomRows(nv), m.bottomRows(nv), 0);
  };
  const MatrixXd u = experiment.excitation.rows() == pr.y.rows() ? experiment.excitation : MatrixXd::Zero(pr.y.rows(), 2);
  std::vector<std::string> in_names = {"excitation_x", "excitation_y"};
  const discrepancy::AugmentedModel no_core =
      discrepancy::AugmentedModel::of(lti::StateSpace::gain(MatrixXd::Zero(pr.y.cols(), u.cols()), 1.0 / o.experiment.rate_hz));
  const auto signature_of = [&](const MatrixXd& m) {
    return discrepancy::residual_signature(u.bottomRows(nv), pr.y.bottomRows(nv), m.bottomRows(nv), no_core, in_names,
                                           o.outputs, 1.0 / o.experiment.rate_hz, o.signature);
  };
  MatrixXd current_output = *first;
  discrepancy::ErrorMeasures now = validation_errors(*first);
  r.baseline = now;
  discrepancy::ResidualSignature sig = signature_of(*first);
  r.signature_before = sig;
  int parameters = 0;
  r.stop_reason = "the largest number of effects (" + std::to_string(o.max_effects) + ") is in";
  for (int round = 0; round < o.max_effects; ++round) {
    if (sig.explained()) {
      r.stop_reason = "the residual is white, independent of the excitation and of every static function tested";
      break;
    }
    if (now.combined < o.negligible_nrmse) {
      r.stop_reason = "the validation NRMSE is below " + format_number(o.negligible_nrmse, 3) +
                      ": what is left is the search's own resolution, not an effect";
      break;
    }
    discrepancy::SelectionRound sr;
    int best = -1;
    double best_gain = std::numeric_limits<double>::infinity();
    amb::SystemParameters best_system = current;
    MatrixXd best_output;
    // A fitted system re-simulated over the whole record and scored on the validation samples.
    const auto score_fit = [&](discrepancy::HypothesisScore& h, const amb::SystemParameters& fitted, std::string where,
                               int added, nlohmann::json params) {
      const std::optional<MatrixXd> m = pr.simulate(fitted);
      if (!m) {
        h.verdict = "the fitted model delevitates";
        sr.hypotheses.push_back(h);
        return;
      }
      const discrepancy::ErrorMeasures after = validation_errors(*m);
      h.fitted = true, h.where = std::move(where), h.parameters = added, h.params = std::move(params);
      if (discrepancy::score_hypothesis(h, now, after, nv, parameters, o.min_improvement) && h.gain < best_gain)
        best = static_cast<int>(sr.hypotheses.size()), best_gain = h.gain, best_system = fitted, best_output = *m;
      sr.hypotheses.push_back(h);
    };
    for (size_t e = 0; e < effects.size(); ++e) {
      const SimulatorEffect& fx = effects[e];
      progress((round + static_cast<double>(e) / effects.size()) / o.max_effects, "round " + std::to_string(round + 1) + ": " + fx.name);
      discrepancy::HypothesisScore h;
      h.name = fx.name;
      h.evidence = evidence_of(fx, sig);
      if (r.fitted.count(fx.planar ? fx.key + "_x" : fx.key) != 0) h.evidence.plausible = false;  // fitted already: not a new effect
      if (fx.planar && !pr.absolute) {
        h.evidence.findings.push_back("a deviation record: the operating point, where misalignment shows, is subtracted");
        h.evidence.plausible = false;
      }
      const double speed = disturbance_frequency(sig);
      if (fx.name == "imbalance" && speed <= 0) h.evidence.plausible = false;
      if (!h.evidence.plausible) {
        h.verdict = "not plausible";
        sr.hypotheses.push_back(h);
        continue;
      }
      amb::SystemParameters trial = current;
      if (fx.name == "imbalance") trial.rotation_speed = refined_frequency(pr.y - current_output, pr.split, speed, o);
      const auto with = [&](double v) {
        amb::SystemParameters s = trial;
        fx.apply(s, v);
        return s;
      };
      double value = 0;
      if (fx.planar) {
        // Each axis in turn from the model's value (x with y as it is, then y with the x found): the two
        // offsets act on different axes, so a pass of each is a search of the pair. Bounds about the model's.
        const double gap = model.nominal_air_gap();
        const std::string kx = fx.key + "_x", ky = fx.key + "_y";
        const double x0 = amb::number_value(trial, kx), y0 = amb::number_value(trial, ky);
        const auto at = [&](double mx, double my) {
          amb::SystemParameters s = trial;
          amb::set_number_value(s, kx, mx), amb::set_number_value(s, ky, my);
          return s;
        };
        const double lo = fx.lower * gap, hi = fx.upper * gap;
        double mx = golden_section([&](double v) { return pr.cost(at(x0 + v, y0)); }, lo, hi, o.search_evaluations);
        double my = golden_section([&](double v) { return pr.cost(at(x0 + mx, y0 + v)); }, lo, hi, o.search_evaluations);
        const bool at_end = std::min(mx - lo, hi - mx) < 0.01 * (hi - lo) || std::min(my - lo, hi - my) < 0.01 * (hi - lo);
        if (!at_end) {
          // A second pass about each value, over the first pass's last bracket (325 µm · 0.618^12 ≈ 1 µm on
          // the sensed bearing): an offset 0.2 µm wrong still leaves 0.5 % of x's NRMSE, which the next round
          // would give to another key (measured: a sensor gain error of −0.0004).
          const double w = (hi - lo) * std::pow(0.5 * (std::sqrt(5.0) - 1), o.search_evaluations - 2);
          const double cx = mx, cy = my;
          mx = golden_section([&](double v) { return pr.cost(at(x0 + v, y0 + cy)); }, cx - w, cx + w, o.search_evaluations);
          my = golden_section([&](double v) { return pr.cost(at(x0 + mx, y0 + v)); }, cy - w, cy + w, o.search_evaluations);
        }
        if (at_end) {
          h.verdict = "rejected: the fitted misalignment (" + format_number(x0 + mx, 4) + ", " + format_number(y0 + my, 4) +
                      ") m is at the end of its search range (±" + format_number(hi, 4) + " m about the model's)";
          sr.hypotheses.push_back(h);
          continue;
        }
        score_fit(h, at(x0 + mx, y0 + my), "system keys " + kx + ", " + ky, 2,
                  {{kx, x0 + mx}, {ky, y0 + my}, {"unit", fx.unit}});
        continue;
      }
      if (fx.whole_samples) {  // delays of 1 … 5 control periods
        double best_cost = std::numeric_limits<double>::infinity();
        for (int d = static_cast<int>(fx.lower); d <= static_cast<int>(fx.upper); ++d) {
          const double v = d / o.experiment.rate_hz, c = pr.cost(with(v));
          if (c < best_cost) best_cost = c, value = v;
        }
      } else if (fx.log_scale) {
        value = std::exp(golden_section([&](double lv) { return pr.cost(with(std::exp(lv))); }, std::log(fx.lower),
                                        std::log(fx.upper), o.search_evaluations));
      } else {
        value = golden_section([&](double v) { return pr.cost(with(v)); }, fx.lower, fx.upper, o.search_evaluations);
      }
      // A value at the end of its range is the search saying "less (or more) than I may try": for the lower
      // end of a strength (a delay of one period aside) that is the effect's absence, for the upper end of a
      // resistance too; either way not a measurement.
      const double t0 = fx.log_scale ? std::log(fx.lower) : fx.lower, t1 = fx.log_scale ? std::log(fx.upper) : fx.upper;
      const double tv = fx.log_scale ? std::log(value) : value;
      if (!fx.whole_samples && std::min(tv - t0, t1 - tv) < 0.01 * (t1 - t0)) {
        h.verdict = "rejected: the fitted " + fx.key + " " + format_number(value, 4) + " " + fx.unit + " is at the end of its search range";
        sr.hypotheses.push_back(h);
        continue;
      }
      const amb::SystemParameters fitted = with(value);
      nlohmann::json params = {{fx.key, value}, {"unit", fx.unit}};
      if (fx.name == "imbalance") params["rotation_speed"] = fitted.rotation_speed;
      score_fit(h, fitted, "system key " + fx.key, fx.name == "imbalance" ? 2 : 1, std::move(params));
    }
    if (best < 0) {
      r.rounds.push_back(sr);
      r.stop_reason = "no plausible effect improves the validation error enough";
      break;
    }
    discrepancy::HypothesisScore& won = sr.hypotheses[static_cast<size_t>(best)];
    won.accepted = true, won.verdict = "accepted";
    for (discrepancy::HypothesisScore& h : sr.hypotheses)
      if (h.verdict == "candidate") h.verdict = "a better effect was accepted in this round";
    current = best_system, current_output = best_output, parameters += won.parameters, now = validation_errors(best_output);
    for (const auto& [k, v] : won.params.items())
      if (v.is_number()) r.fitted[k] = v.get<double>();
    r.effects.push_back({won.name, won.where, won.evidence.findings, won.params, won.parameters, won.gain, now});
    r.rounds.push_back(sr);
    sig = signature_of(best_output);
  }
  r.final = now, r.signature_after = sig, r.simulations = pr.simulations;
  progress(1, "done");
  return r;
}

nlohmann::json simulator_discrepancy_to_json(const SimulatorDiscrepancyResult& r) {
  const auto errors = [&r](const discrepancy::ErrorMeasures& e) {
    nlohmann::json nrmse, r2, rms;
    for (size_t i = 0; i < r.output_names.size(); ++i) {
      const auto k = static_cast<Index>(i);
      nrmse[r.output_names[i]] = e.nrmse[k], r2[r.output_names[i]] = e.r2[k], rms[r.output_names[i]] = e.rms[k];
    }
    return nlohmann::json{{"nrmse", nrmse}, {"r2", r2}, {"rms", rms}, {"combined_nrmse", e.combined}};
  };
  nlohmann::json effects = nlohmann::json::array(), rounds = nlohmann::json::array();
  for (const discrepancy::FoundEffect& e : r.effects)
    effects.push_back({{"name", e.name}, {"where", e.where}, {"evidence", e.evidence}, {"params", e.params},
                       {"parameters", e.parameters}, {"gain", e.gain}, {"after", errors(e.after)}});
  for (const discrepancy::SelectionRound& sr : r.rounds) {
    nlohmann::json hs = nlohmann::json::array();
    for (const discrepancy::HypothesisScore& h : sr.hypotheses)
      hs.push_back({{"name", h.name}, {"fitted", h.fitted}, {"accepted", h.accepted}, {"verdict", h.verdict},
                    {"params", h.fitted ? h.params : nlohmann::json()}, {"gain", h.fitted ? nlohmann::json(h.gain) : nlohmann::json()}});
    rounds.push_back({{"hypotheses", hs}});
  }
  return {{"format", "ambstudio.simulator_discrepancy/1"}, {"outputs", r.output_names},
          {"record", r.absolute_record ? "absolute" : "deviations"}, {"baseline", errors(r.baseline)}, {"final", errors(r.final)},
          {"effects", effects}, {"fitted", r.fitted}, {"rounds", rounds}, {"stop_reason", r.stop_reason},
          {"simulations", r.simulations}, {"samples", r.samples}, {"estimation_samples", r.estimation_samples}};
}

}  // namespace ambstudio::pipeline
