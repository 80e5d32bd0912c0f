#include "pipeline/dynamic_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "lti/analysis.hpp"
#include "lti/conversions.hpp"
#include "lti/simulate.hpp"
#include "mu/block_structure.hpp"
#include "mu/mu_json.hpp"
#include "signals/excitation.hpp"
#include "spectral/fft.hpp"

namespace ambstudio::pipeline {
namespace {

using Strings = std::vector<std::string>;

Strings names_of(const std::vector<lti::Signal>& signals) {
  Strings n;
  for (const auto& s : signals) n.push_back(s.name);
  return n;
}

}  // namespace

void check_dynamic_uncertainty_options(const DynamicUncertaintyOptions& o) {
  require(std::isfinite(o.amplitude_m) && o.amplitude_m > 0, "amplitude_m", "expected a positive amplitude in metres");
  require(std::isfinite(o.f0_hz) && o.f0_hz > 0, "f0_hz", "expected a positive frequency");
  require(std::isfinite(o.f1_hz) && o.f1_hz > o.f0_hz, "f1_hz", "expected a band top above f0_hz");
  require(std::isfinite(o.period_s) && o.period_s > 0 && o.period_s <= 100, "period_s", "expected a period in (0, 100] s");
  require(o.f0_hz * o.period_s >= 1, "period_s",
          "the line spacing 1/period_s = " + format_number(1 / o.period_s) + " Hz must not exceed f0_hz");
  require(o.periods >= 2 && o.periods <= 100, "periods", "expected 2 … 100 periods (the first lets the start-up decay)");
  require(std::isfinite(o.mu_fmin_hz) && o.mu_fmin_hz > 0, "mu_fmin_hz", "expected a positive frequency");
  require(o.mu_points >= 2, "mu_points", "expected at least 2 grid points");
}

namespace {

/// The subsystem's model inside the loop, read and written in place.
lti::StateSpace& subsystem_model(AmbLoopModels& m, UncertainSubsystem s) {
  const bool self_sensing = m.amplifier.has_value();
  require(s == UncertainSubsystem::Plant || self_sensing, "subsystem '" + std::string(to_string(s)) + "'",
          "a sensed bearing's loop has one identified model, the plant (its amplifiers included)");
  if (s == UncertainSubsystem::Amplifier) return *m.amplifier;
  if (s == UncertainSubsystem::SelfSensing) return *m.self_sensing;
  return m.plant;
}

/// The reference on one axis (the other quiet), `periods` repetitions of one multisine period.
AmbExperiment axis_experiment(const DynamicUncertaintyOptions& o, int axis, double rate, std::vector<double>& lines) {
  signals::MultisineOptions ms;
  ms.amplitude = o.amplitude_m, ms.f0_hz = o.f0_hz, ms.f1_hz = o.f1_hz, ms.seed = o.seed + static_cast<std::uint64_t>(axis);
  ms.timing.duration = o.period_s, ms.timing.rate_hz = rate;
  const signals::Excitation period = signals::multisine(ms);
  lines = period.frequencies_hz;
  const Eigen::Index n = period.values.rows();
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n * o.periods, 2);
  for (int k = 0; k < o.periods; ++k) e.block(n * k, axis, n, 1) = period.values.col(0);
  const std::string name = axis == 0 ? "x" : "y";
  return {name, "random-phase multisine " + format_number(o.amplitude_m) + " m, " + format_number(o.f0_hz) + "–" +
                    format_number(o.f1_hz) + " Hz, on " + name + " at point 1, " + std::to_string(o.periods) + " periods of " +
                    format_number(o.period_s) + " s",
          amb::InjectionPoint::Reference, e, rate};
}

/// The spectrum of each column at the lines, averaged over the record's last `periods` periods of n samples
/// (the record holds an integer number of periods of the multisine: no leakage).
Eigen::MatrixXcd line_spectra(const Eigen::MatrixXd& record, Eigen::Index n, int periods, const std::vector<double>& lines,
                              double period_s) {
  Eigen::MatrixXcd s = Eigen::MatrixXcd::Zero(static_cast<Eigen::Index>(lines.size()), record.cols());
  const Eigen::Index first = record.rows() - n * periods;
  for (Eigen::Index c = 0; c < record.cols(); ++c)
    for (int p = 0; p < periods; ++p) {
      const Eigen::VectorXcd bins = spectral::fft_real(record.col(c).segment(first + n * p, n));
      for (std::size_t k = 0; k < lines.size(); ++k) s(static_cast<Eigen::Index>(k), c) += bins(std::lround(lines[k] * period_s));
    }
  return s / static_cast<double>(periods);
}

ExperimentSpectra axis_spectra(const amb::SystemParameters& system, const lti::StateSpace& probed_loop, const AmbExperiment& e,
                         const ExperimentOptions& eo, const Strings& names, const DynamicUncertaintyOptions& o,
                         const std::vector<double>& lines) {
  ExperimentOptions run_options = eo;
  run_options.signals = {"ref_x", "ref_y"};
  run_options.signals.insert(run_options.signals.end(), names.begin(), names.end());
  const ExperimentRecord run = run_experiment(system, e, run_options);
  require(run.summary.levitated, "experiment on " + e.name,
          "the rotor delevitated at " + format_number(run.summary.delevitation_time - eo.settle_s) +
              " s into the excitation: lower amplitude_m or the band (stay in region A of the frequency-amplitude graph)");
  const io::TimeSeries& r = run.deviations;
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(r.samples(), 4);
  u.leftCols(2) = r.columns({"ref_x", "ref_y"});  // the references as recorded: the same anti-alias filter as the signals
  const Eigen::MatrixXd y = lti::lsim(probed_loop, u).y;
  const Strings loop_outputs = names_of(probed_loop.outputs());
  Eigen::MatrixXd model(r.samples(), static_cast<Eigen::Index>(names.size()));
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto at = std::find(loop_outputs.begin(), loop_outputs.end(), names[k]);
    model.col(static_cast<Eigen::Index>(k)) = y.col(at - loop_outputs.begin());
  }
  const auto n = static_cast<Eigen::Index>(std::lround(o.period_s * e.excitation_rate_hz));
  require(r.samples() >= n * o.periods, "experiment on " + e.name, "the record is shorter than its periods");
  return {e.name, names, line_spectra(r.columns(names), n, o.periods - 1, lines, o.period_s),
          line_spectra(model, n, o.periods - 1, lines, o.period_s)};
}

/// The channel input → output from the experiment that excites the input most (section 4.4.2: each axis
/// excited independently to minimise cross-talk).
ChannelMismatch channel_mismatch(const std::vector<ExperimentSpectra>& spectra, const std::string& input, const std::string& output,
                                 const std::vector<double>& lines, const uncertainty::WeightFitOptions& fit) {
  const auto column = [](const ExperimentSpectra& s, const std::string& name) {
    return static_cast<Eigen::Index>(std::find(s.names.begin(), s.names.end(), name) - s.names.begin());
  };
  const ExperimentSpectra* best = &spectra[0];
  for (const ExperimentSpectra& s : spectra)
    if (s.measured.col(column(s, input)).squaredNorm() > best->measured.col(column(*best, input)).squaredNorm()) best = &s;
  ChannelMismatch c;
  c.input = input, c.output = output, c.excited_axis = best->axis, c.frequency_hz = lines;
  const Eigen::Index i = column(*best, input), j = column(*best, output);
  c.measured = best->measured.col(j).cwiseQuotient(best->measured.col(i));
  c.nominal = best->nominal.col(j).cwiseQuotient(best->nominal.col(i));
  require(c.measured.allFinite() && c.nominal.allFinite(), "channel " + input + " → " + output,
          "the input " + input + " has no content at a multisine line: its ETFE is undefined");
  for (std::size_t m = 0; m < kMismatchModels.size(); ++m) c.mismatch[m] = mismatch_magnitude(kMismatchModels[m], c.measured, c.nominal);
  uncertainty::MagnitudeData data;
  data.frequency_hz = Eigen::Map<const Eigen::VectorXd>(lines.data(), static_cast<Eigen::Index>(lines.size()));
  data.magnitude = c.mismatch[0];
  c.weight = uncertainty::fit_weight(data, fit);
  return c;
}

std::string channel_name(const ChannelMismatch& c) { return c.output + "_" + c.input; }

/// The upper bound's peak over the sweep's points inside the measured band, and the warning when the whole
/// sweep's peak lies outside it.
void in_band_peak(DynamicUncertaintyStudy& s) {
  const std::vector<double> f = s.mu.at("frequency_hz").get<std::vector<double>>(), upper = s.mu.at("upper").get<std::vector<double>>();
  for (std::size_t k = 0; k < f.size(); ++k)
    if (f[k] >= s.band_f0_hz && f[k] <= s.band_f1_hz && upper[k] > s.mu_peak_in_band) s.mu_peak_in_band = upper[k], s.peak_in_band_hz = f[k];
  s.scale_factor_in_band = s.mu_peak_in_band > 0 ? 1 / s.mu_peak_in_band : INFINITY;
  const double at = s.mu.value("peak_frequency_hz", 0.0);
  if (at < s.band_f0_hz || at > s.band_f1_hz)
    s.mu["warnings"].push_back("the peak is at " + format_number(at) + " Hz, outside the band " + format_number(s.band_f0_hz) + "–" +
                               format_number(s.band_f1_hz) + " Hz where the weights were measured: there μ rests on their "
                               "extrapolation; inside the band μ peaks at " + format_number(s.mu_peak_in_band) + " (" +
                               format_number(s.peak_in_band_hz) + " Hz)");
}

}  // namespace

namespace {

struct SubsystemNames {
  UncertainSubsystem subsystem;
  const char* name;   // to_string, and what uncertain_subsystem_from_string reads
  const char* label;  // in prose
};
constexpr SubsystemNames kSubsystemNames[] = {{UncertainSubsystem::Amplifier, "amplifier", "power amplifier"},
                                              {UncertainSubsystem::Plant, "plant", "AMB plant"},
                                              {UncertainSubsystem::SelfSensing, "self_sensing", "DCM self-sensing module"}};

const SubsystemNames& names_of(UncertainSubsystem s) {
  for (const SubsystemNames& n : kSubsystemNames)
    if (n.subsystem == s) return n;
  static constexpr SubsystemNames unknown{UncertainSubsystem::Plant, "?", "?"};  // not an enumerator
  return unknown;
}

}  // namespace

UncertainSubsystem uncertain_subsystem_from_string(const std::string& text) {
  for (const SubsystemNames& n : kSubsystemNames)
    if (text == n.name) return n.subsystem;
  throw InvalidInput("subsystem '" + text + "': expected amplifier, plant or self_sensing");
}

const char* to_string(UncertainSubsystem s) { return names_of(s).name; }

const char* label(UncertainSubsystem s) { return names_of(s).label; }

const char* to_string(MismatchModel m) {
  switch (m) {
    case MismatchModel::Additive: return "additive";
    case MismatchModel::MultiplicativeInput: return "multiplicative_input";
    case MismatchModel::MultiplicativeOutput: return "multiplicative_output";
    case MismatchModel::InverseAdditive: return "inverse_additive";
    case MismatchModel::InverseMultiplicativeInput: return "inverse_multiplicative_input";
    case MismatchModel::InverseMultiplicativeOutput: return "inverse_multiplicative_output";
  }
  return "?";
}

Eigen::VectorXd mismatch_magnitude(MismatchModel model, const Eigen::VectorXcd& G, const Eigen::VectorXcd& Gn) {
  require(G.size() == Gn.size(), "mismatch", "the measured and nominal ETFEs differ in length");
  const Eigen::ArrayXcd g = G.array(), gn = Gn.array();
  switch (model) {
    case MismatchModel::Additive: return (g - gn).abs().matrix();
    case MismatchModel::MultiplicativeInput:  // SISO: Ḡ⁻¹G = GḠ⁻¹
    case MismatchModel::MultiplicativeOutput: return (g / gn - 1.0).abs().matrix();
    case MismatchModel::InverseAdditive: return (1.0 / gn - 1.0 / g).abs().matrix();
    case MismatchModel::InverseMultiplicativeInput:  // SISO: G⁻¹Ḡ = ḠG⁻¹
    case MismatchModel::InverseMultiplicativeOutput: return (1.0 - gn / g).abs().matrix();
  }
  return {};
}

lti::StateSpace DynamicUncertaintyStudy::n11() const {
  std::vector<int> k(channels.size());
  std::iota(k.begin(), k.end(), 0);
  return M.select(k, k);
}

lti::StateSpace with_additive_weights(const lti::StateSpace& G, const std::vector<ChannelMismatch>& channels, double scale) {
  const Strings in = names_of(G.inputs()), out = names_of(G.outputs());
  const auto index = [](const Strings& names, const std::string& name, const std::string& what) {
    const auto at = std::find(names.begin(), names.end(), name);
    require(at != names.end(), "weight on " + name, "the subsystem has no " + what + " named '" + name + "'");
    return static_cast<Eigen::Index>(at - names.begin());
  };
  std::vector<lti::StateSpace> W;
  Eigen::Index n = G.num_states();
  for (const ChannelMismatch& c : channels) {
    lti::ConversionOptions tustin;
    tustin.method = lti::Discretization::Tustin;
    try {
      const lti::StateSpace w = uncertainty::weight_state_space(c.weight);
      W.push_back(G.Ts() > 0 ? lti::c2d(w, G.Ts(), tustin) : w);
    } catch (const std::runtime_error& e) {  // an improper weight, or one of hundreds of factors (the thesis fitter's)
      throw NumericalFailure("the weight of channel " + c.input + " → " + c.output + " (" + std::to_string(c.weight.order_num) +
                             " zeros, " + std::to_string(c.weight.order_den) + " poles) has no usable state-space model: " + e.what() +
                             "; fit it with the lowest-order method");
    }
    n += W.back().num_states();
  }
  const Eigen::Index K = static_cast<Eigen::Index>(channels.size()), ni = G.num_inputs(), no = G.num_outputs();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, K + ni), C = Eigen::MatrixXd::Zero(K + no, n),
                  D = Eigen::MatrixXd::Zero(K + no, K + ni);
  const Eigen::Index ng = G.num_states();
  A.topLeftCorner(ng, ng) = G.A();
  B.block(0, K, ng, ni) = G.B();
  C.block(K, 0, no, ng) = G.C();
  D.block(K, K, no, ni) = G.D();
  std::vector<lti::Signal> inputs, outputs;
  Eigen::Index at = ng;
  for (Eigen::Index k = 0; k < K; ++k) {
    const ChannelMismatch& c = channels[static_cast<std::size_t>(k)];
    const lti::StateSpace& w = W[static_cast<std::size_t>(k)];
    const Eigen::Index m = index(in, c.input, "input"), y = index(out, c.output, "output"), nw = w.num_states();
    A.block(at, at, nw, nw) = w.A();
    B.block(at, K + m, nw, 1) = w.B();  // z_k = α W(u_m)
    C.block(k, at, 1, nw) = scale * w.C();
    D(k, K + m) = scale * w.D()(0, 0);
    D(K + y, k) = 1;  // y_n += w_k
    at += nw;
    inputs.push_back({"w_" + channel_name(c), G.outputs()[static_cast<std::size_t>(y)].unit});
    outputs.push_back({"z_" + channel_name(c), G.outputs()[static_cast<std::size_t>(y)].unit});
  }
  lti::StateSpace r(A, B, C, D, G.Ts());
  inputs.insert(inputs.end(), G.inputs().begin(), G.inputs().end());
  outputs.insert(outputs.end(), G.outputs().begin(), G.outputs().end());
  r.set_inputs(inputs);
  r.set_outputs(outputs);
  return r;
}

DynamicUncertaintyStudy dynamic_uncertainty_study(const amb::SystemParameters& system, const AmbLoopModels& models,
                                                  const DynamicUncertaintyOptions& o) {
  check_dynamic_uncertainty_options(o);
  const auto report = [&](double f, const std::string& m) {
    o.cancel.throw_if_cancelled();
    if (o.progress) o.progress(f, m);
  };
  AmbLoopModels m = models;
  const lti::StateSpace nominal = subsystem_model(m, o.subsystem);  // refuses a subsystem the loop does not have
  const lti::StateSpace probed = close_amb_loop(models, AmbLoopOptions{true});
  if (!lti::is_stable(probed))
    throw NumericalFailure("dynamic uncertainty: the nominal loop is not stable, so it has no stability margin");
  const double rate = 1.0 / models.controller.Ts();
  ExperimentOptions eo = o.experiment;
  eo.rate_hz = rate, eo.cancel = o.cancel;
  if (system.dcm_self_sensing && !eo.dcm) {
    report(0, "calibrating DCM self-sensing");
    eo.dcm = amb::calibrate_dcm(system);
  }
  Strings names = names_of(nominal.inputs());
  for (const auto& s : nominal.outputs()) names.push_back(s.name);
  std::vector<double> lines;
  DynamicUncertaintyStudy s;
  s.subsystem = o.subsystem;
  std::vector<ExperimentSpectra>& spectra = s.experiments;
  std::string excitation;
  for (int axis = 0; axis < 2; ++axis) {
    report(0.05 + 0.3 * axis, std::string("simulator and LTI loop, reference on ") + (axis ? "y" : "x"));
    const AmbExperiment e = axis_experiment(o, axis, rate, lines);
    excitation += (axis ? "; " : "") + e.description;
    spectra.push_back(axis_spectra(system, probed, e, eo, names, o, lines));
  }
  report(0.65, "ETFEs and weights per channel");
  for (const auto& out : nominal.outputs())
    for (const auto& in : nominal.inputs()) s.channels.push_back(channel_mismatch(spectra, in.name, out.name, lines, o.fit));
  s.M = close_amb_loop(weighted_loop_models(models, s));
  for (std::size_t k = 0; k < s.channels.size(); ++k) s.blocks += (k ? ",c1" : "c1");
  report(0.75, "mu sweep");
  mu::MuSweepOptions mo;
  mo.fmin_hz = o.mu_fmin_hz, mo.fmax_hz = 0.5 * rate, mo.points = o.mu_points, mo.cancel = o.cancel;
  s.mu = mu::mu_study_json(s.n11(), mu::BlockStructure::parse(s.blocks), mo);
  const double peak = s.mu.value("mu_upper_peak", 0.0);
  s.scale_factor = peak > 0 ? 1 / peak : INFINITY;
  s.band_f0_hz = lines.front(), s.band_f1_hz = lines.back();
  in_band_peak(s);
  s.description = std::string("additive dynamic uncertainty in the ") + label(o.subsystem) + " (sections 4.4.2, 5.3): " + excitation + "; " +
                  std::to_string(s.channels.size()) + " channels, weights by " + uncertainty::to_string(o.fit.method);
  s.mu["source"] = s.description;
  report(1, "done");
  return s;
}

AmbLoopModels weighted_loop_models(const AmbLoopModels& models, const DynamicUncertaintyStudy& study, double scale) {
  AmbLoopModels m = models;
  lti::StateSpace& g = subsystem_model(m, study.subsystem);
  g = with_additive_weights(g, study.channels, scale);
  return m;
}

nlohmann::json summary_to_json(const DynamicUncertaintyStudy& s) {
  nlohmann::json channels = nlohmann::json::array();
  for (const ChannelMismatch& c : s.channels) {
    Eigen::Index at = 0;
    const double peak = c.mismatch[0].maxCoeff(&at);
    channels.push_back({{"input", c.input}, {"output", c.output}, {"excited_axis", c.excited_axis},
                        {"order_num", c.weight.order_num}, {"order_den", c.weight.order_den},
                        {"max_under_db", c.weight.deviation.max_under_db}, {"max_over_db", c.weight.deviation.max_over_db},
                        {"within_tolerance", c.weight.within_tolerance}, {"peak_additive", peak},
                        {"peak_additive_hz", c.frequency_hz[static_cast<std::size_t>(at)]}});
  }
  const auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j = {{"subsystem", to_string(s.subsystem)}, {"channels", channels}, {"blocks", s.blocks},
                      {"scale_factor", finite(s.scale_factor)}, {"band_hz", {s.band_f0_hz, s.band_f1_hz}},
                      {"mu_peak_in_band", s.mu_peak_in_band}, {"peak_in_band_hz", s.peak_in_band_hz},
                      {"scale_factor_in_band", finite(s.scale_factor_in_band)}, {"description", s.description}};
  for (const char* key : {"mu_upper_peak", "mu_lower_peak", "peak_frequency_hz", "margin", "warnings"})
    j[key] = s.mu.contains(key) ? s.mu[key] : nlohmann::json(nullptr);
  return j;
}

std::string channel_etfe_csv(const ChannelMismatch& c) {
  std::string text = "# ETFE of the mismatch " + c.input + " -> " + c.output + " (reference section 4.4.2, table 4.1), from the " +
                     c.excited_axis + " experiment; 'magnitude' is the additive one (4.20), for weights --etfe\n# units: Hz,1,1,1,1,1";
  for (std::size_t m = 1; m < kMismatchModels.size(); ++m) text += ",1";
  text += "\nfrequency_hz,magnitude,measured_re,measured_im,nominal_re,nominal_im";
  for (std::size_t m = 1; m < kMismatchModels.size(); ++m) text.append(",").append(to_string(kMismatchModels[m]));
  text += "\n";
  for (std::size_t k = 0; k < c.frequency_hz.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    std::vector<double> row = {c.frequency_hz[k], c.mismatch[0](i), c.measured(i).real(), c.measured(i).imag(),
                               c.nominal(i).real(), c.nominal(i).imag()};
    for (std::size_t m = 1; m < kMismatchModels.size(); ++m) row.push_back(c.mismatch[m](i));
    for (std::size_t v = 0; v < row.size(); ++v) text.append(v ? "," : "").append(format_number(row[v], 17));
    text += "\n";
  }
  return text;
}

}  // namespace ambstudio::pipeline
