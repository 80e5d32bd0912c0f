#include "discrepancy/discrepancy_analysis.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "discrepancy/effect_support.hpp"
#include "ident/innovations_model.hpp"
#include "io/model_file.hpp"
#include "lti/conversions.hpp"

namespace ambstudio::discrepancy {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

void progress(const DiscrepancyOptions& o, double f, const std::string& what) {
  o.cancel.throw_if_cancelled();
  if (o.progress) o.progress(f, what);
}

/// The given model at the data's Ts, its inputs and outputs in the data's order (by name when it has the
/// data's names, else by position when the counts agree).
lti::StateSpace given_core(const lti::StateSpace& model, const ident::IdentificationData& d) {
  lti::StateSpace g = model;
  if (model.is_discrete()) {
    require(std::abs(model.Ts() - d.Ts) <= 1e-9 * d.Ts, "model",
            "its Ts " + format_number(model.Ts()) + " s differs from the data's " + format_number(d.Ts) + " s");
  } else {
    g = lti::c2d(model, d.Ts);  // the data's inputs are held between samples (ZOH)
  }
  const auto count = [](Index n, const char* what) { return std::to_string(n) + " " + what; };
  require(g.num_inputs() == d.u.cols() && g.num_outputs() == d.y.cols(), "model",
          "it has " + count(g.num_inputs(), "inputs") + " and " + count(g.num_outputs(), "outputs") + ", the data " +
              count(d.u.cols(), "inputs") + " and " + count(d.y.cols(), "outputs"));
  const auto index = [](const std::vector<lti::Signal>& signals, const std::string& name, const char* what) {
    std::string names;
    for (size_t k = 0; k < signals.size(); ++k) {
      if (signals[k].name == name) return static_cast<int>(k);
      names += (k ? ", " : "") + signals[k].name;
    }
    throw InvalidInput(std::string("model: has no ") + what + " named '" + name + "' (its " + what + "s: " + names +
                       "); name the model's signals as the data's");
  };
  std::vector<int> in, out;
  for (const std::string& n : d.input_names) in.push_back(index(g.inputs(), n, "input"));
  for (const std::string& n : d.output_names) out.push_back(index(g.outputs(), n, "output"));
  return in.empty() || out.empty() ? g : g.select(out, in);
}

/// An unstable core cannot be simulated (its error diverges whatever it lacks): it predicts instead, with
/// the gain that corrects its unstable modes alone (prediction_gain), and says so in `model_source`.
void predict_if_unstable(AugmentedModel& m, const MatrixXd& y_estimation, DiscrepancyResult& r) {
  const double radius = ident::spectral_radius(m.core.A());
  if (radius < 1) return;
  try {
    m.correction = prediction_gain(m.core, support::spreads(y_estimation));  // R: each output's spread
  } catch (const NumericalFailure& e) {
    throw NumericalFailure("the model is unstable (spectral radius " + format_number(radius, 6) +
                           ") and cannot be turned into a predictor: " + e.what());
  }
  r.prediction = true;
  r.model_source += "; unstable (spectral radius " + format_number(radius, 6) +
                    "): scored by one-step prediction, only its unstable modes corrected by the measured outputs "
                    "(predictor spectral radius " + format_number(ident::spectral_radius(m.response_core().A()), 6) + ")";
}

struct Parts {
  ident::IdentificationData estimation, validation;
  Index skip_e = 0, skip_v = 0;
};

FitContext context(const AugmentedModel& m, const Parts& p, const DiscrepancyResult& r, const ResidualSignature& s,
                   const std::function<lti::StateSpace(const MatrixXd&)>& refit, const DiscrepancyOptions& o) {
  return FitContext{m, p.estimation.u, p.estimation.y, r.split.estimation.begin, p.skip_e, p.estimation.Ts, s, refit, o.cancel};
}

std::vector<std::unique_ptr<Effect>> chosen_effects(const std::vector<std::string>& names) {
  std::vector<std::unique_ptr<Effect>> lib = effect_library(), out;
  if (names.empty()) return lib;
  for (const std::string& n : names) {
    const auto it = std::find_if(lib.begin(), lib.end(), [&n](const auto& e) { return e && e->name() == n; });
    if (it == lib.end()) {
      std::string known;
      for (const std::string& k : effect_names()) known += (known.empty() ? "" : ", ") + k;
      throw InvalidInput("effects: unknown effect '" + n + "' (known: " + known + ")");
    }
    out.push_back(std::move(*it));
  }
  return out;
}

}  // namespace

bool score_hypothesis(HypothesisScore& h, const ErrorMeasures& before, const ErrorMeasures& after, Index samples,
                      int parameters, double min_improvement) {
  h.gain = after.combined / before.combined;
  h.criterion_change = information_criterion(after, samples, parameters + h.parameters) -
                       information_criterion(before, samples, parameters);
  h.verdict = rejection(before, after, samples, parameters, h.parameters, min_improvement);
  if (!h.verdict.empty()) return false;
  h.verdict = "candidate";
  return true;
}

DiscrepancyResult analyse_discrepancy(const ident::IdentificationData& data, const ident::DataSplit& split,
                                      const std::optional<lti::StateSpace>& model, const DiscrepancyOptions& o) {
  ident::check_split(split, data.samples());
  require(o.max_effects >= 0 && o.min_improvement >= 0 && o.min_improvement < 1, "options",
          "max_effects ≥ 0 and min_improvement in [0, 1) expected");
  const std::vector<std::unique_ptr<Effect>> library = chosen_effects(o.effects);
  DiscrepancyResult r;
  r.input_names = data.input_names, r.output_names = data.output_names, r.Ts = data.Ts, r.split = split;
  Parts p{data.slice(split.estimation.begin, split.estimation.end), data.slice(split.validation.begin, split.validation.end), 0, 0};
  const Index min_samples = 20 * o.signature.max_lag;
  ident::check_identification_data(p.estimation, min_samples, "estimation part");
  ident::check_identification_data(p.validation, min_samples, "validation part");

  progress(o, 0.0, model ? "discretising the model" : "fitting the nominal model");
  lti::StateSpace core = lti::StateSpace::gain(MatrixXd::Zero(1, 1), data.Ts);
  std::function<lti::StateSpace(const MatrixXd&)> refit;
  if (model) {
    core = given_core(*model, data);
    r.model_source = std::string("given (") + (model->is_discrete() ? "discrete" : "continuous, ZOH-discretised at Ts") +
                     ", " + std::to_string(core.num_states()) + " states)";
  } else {
    ident::IdentificationRequest req;
    req.method = o.method, req.order = o.order, req.focus = o.focus, req.cancel = o.cancel;
    const ident::IdentificationResult fit = ident::identify(p.estimation, p.validation, req);
    core = fit.model.plant;
    r.model_source = std::string("fitted: ") + ident::to_string(o.method) + " order " + std::to_string(fit.order) +
                     " on samples " + ident::sample_range_text(split.estimation);
    req.order = fit.order;
    const ident::IdentificationData& est = p.estimation;
    refit = [est, req](const MatrixXd& v) {
      ident::IdentificationData d{v, est.y, est.Ts, {}, est.output_names};
      for (Index j = 0; j < v.cols(); ++j) d.input_names.push_back("v" + std::to_string(j + 1));
      return ident::identify(d, d, req).model.plant;
    };
  }
  core.set_input_names(data.input_names.empty() ? std::vector<std::string>{} : data.input_names);
  AugmentedModel current = AugmentedModel::of(core);
  if (!data.output_names.empty()) current.core.set_output_names(data.output_names);
  predict_if_unstable(current, p.estimation.y, r);
  if (r.prediction) refit = nullptr;  // a re-estimated core would not fit the prediction gain's states
  p.skip_e = transient_samples(current, static_cast<Index>(o.max_transient_fraction * p.estimation.samples()));
  p.skip_v = o.estimate_initial_state ? 0 : transient_samples(current, static_cast<Index>(o.max_transient_fraction * p.validation.samples()));
  r.skip_estimation = p.skip_e, r.skip_validation = p.skip_v, r.initial_state_estimated = o.estimate_initial_state;

  // Each model's validation response starts from the core state that fits the part's first samples best.
  const auto validate = [&](const AugmentedModel& m, MatrixXd& y_model) {
    const Index nv_all = p.validation.samples();
    const VectorXd x0 = o.estimate_initial_state
                            ? estimate_initial_state(m, p.validation.u, p.validation.y, split.validation.begin,
                                                     std::max<Index>(1000, 3 * transient_samples(m, nv_all)))
                            : VectorXd();
    y_model = simulate(m, p.validation.u, split.validation.begin, p.validation.y, x0);
    return error_measures(p.validation.y, y_model, p.skip_v);
  };
  const auto signature_of = [&](const MatrixXd& y_model) {
    return residual_signature(p.validation.u.bottomRows(p.validation.samples() - p.skip_v),
                              p.validation.y.bottomRows(p.validation.samples() - p.skip_v),
                              y_model.bottomRows(y_model.rows() - p.skip_v), current, data.input_names,
                              data.output_names, data.Ts, o.signature);
  };
  progress(o, 0.1, "the baseline residual");
  r.y_validation = p.validation.y;
  ErrorMeasures now = validate(current, r.y_baseline);
  r.baseline = now;
  ResidualSignature sig = signature_of(r.y_baseline);
  r.signature_before = sig;
  int parameters = 0;
  const Index nv = p.validation.samples() - p.skip_v;
  r.stop_reason = "the largest number of effects (" + std::to_string(o.max_effects) + ") is in";
  for (int round = 0; round < o.max_effects; ++round) {
    if (sig.explained()) {
      r.stop_reason = "the residual is white, independent of the inputs and of every static function tested";
      break;
    }
    SelectionRound sr;
    int best = -1;
    double best_gain = std::numeric_limits<double>::infinity();
    AugmentedModel best_model = current;
    for (size_t e = 0; e < library.size(); ++e) {
      progress(o, 0.1 + 0.85 * (round + static_cast<double>(e) / library.size()) / o.max_effects,
               "round " + std::to_string(round + 1) + ": " + library[e]->name());
      HypothesisScore h;
      h.name = library[e]->name();
      h.evidence = library[e]->evidence(sig, current);
      if (!h.evidence.plausible) {
        h.verdict = "not plausible: no finding beyond its threshold";
        sr.hypotheses.push_back(h);
        continue;
      }
      std::vector<EffectFit> fits;
      h.verdict = "no variant applies to this model";
      try {
        fits = library[e]->fit(context(current, p, r, sig, refit, o));
      } catch (const InvalidInput& ex) {  // a re-estimation the data cannot support
        h.verdict = std::string("could not be fitted: ") + ex.what();
      } catch (const NumericalFailure& ex) {
        h.verdict = std::string("could not be fitted: ") + ex.what();
      }
      double best_variant = std::numeric_limits<double>::infinity();
      for (const EffectFit& f : fits) {
        MatrixXd ym;
        ErrorMeasures after;
        try {
          after = validate(f.model, ym);
        } catch (const NumericalFailure& ex) {
          continue;  // a variant that diverges on the validation input explains nothing
        }
        if (!(after.combined < best_variant)) continue;
        best_variant = after.combined;
        h.fitted = true, h.where = f.where, h.params = f.params, h.parameters = f.parameters;
        if (score_hypothesis(h, now, after, nv, parameters, o.min_improvement) && h.gain < best_gain)
          best = static_cast<int>(sr.hypotheses.size()), best_gain = h.gain, best_model = f.model;
      }
      sr.hypotheses.push_back(h);
    }
    if (best < 0) {
      r.rounds.push_back(sr);
      r.stop_reason = "no plausible effect improves the validation error enough";
      break;
    }
    HypothesisScore& won = sr.hypotheses[static_cast<size_t>(best)];
    won.accepted = true, won.verdict = "accepted";
    for (HypothesisScore& h : sr.hypotheses)
      if (h.verdict == "candidate") h.verdict = "a better effect was accepted in this round";
    current = best_model;
    parameters += won.parameters;
    MatrixXd ym;
    now = validate(current, ym);
    r.effects.push_back({won.name, won.where, won.evidence.findings, won.params, won.parameters, won.gain, now});
    std::stable_sort(sr.hypotheses.begin(), sr.hypotheses.end(),
                     [](const HypothesisScore& a, const HypothesisScore& b) { return a.fitted && (!b.fitted || a.gain < b.gain); });
    r.rounds.push_back(sr);
    sig = signature_of(ym);
  }
  r.final = now;
  r.signature_after = sig;
  r.model = current;
  validate(current, r.y_final);
  progress(o, 1.0, "done");
  return r;
}

namespace {
nlohmann::json vec(const VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

nlohmann::json errors_json(const ErrorMeasures& e, const std::vector<std::string>& outputs) {
  nlohmann::json nrmse, r2, rms;
  for (size_t i = 0; i < outputs.size(); ++i) {
    nrmse[outputs[i]] = e.nrmse[static_cast<Index>(i)];
    r2[outputs[i]] = e.r2[static_cast<Index>(i)];
    rms[outputs[i]] = e.rms[static_cast<Index>(i)];
  }
  return {{"nrmse", nrmse}, {"r2", r2}, {"rms", rms}, {"combined_nrmse", e.combined}};
}

nlohmann::json columns(const MatrixXd& m, const std::vector<std::string>& names) {
  nlohmann::json j;
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = vec(m.col(static_cast<Index>(i)));
  return j;
}

nlohmann::json clip_json(const Clip& c) {
  return {{"lower", std::isfinite(c.lower) ? nlohmann::json(c.lower) : nlohmann::json()},
          {"upper", std::isfinite(c.upper) ? nlohmann::json(c.upper) : nlohmann::json()}};
}
Clip clip_from(const nlohmann::json& j) {
  Clip c;
  if (!j.at("lower").is_null()) c.lower = j.at("lower").get<double>();
  if (!j.at("upper").is_null()) c.upper = j.at("upper").get<double>();
  return c;
}
}  // namespace

nlohmann::json report_to_json(const DiscrepancyResult& r) {
  nlohmann::json effects = nlohmann::json::array(), rounds = nlohmann::json::array();
  for (const FoundEffect& e : r.effects)
    effects.push_back({{"name", e.name}, {"where", e.where}, {"evidence", e.evidence}, {"params", e.params},
                       {"parameters", e.parameters}, {"gain", e.gain}, {"after", errors_json(e.after, r.output_names)}});
  for (const SelectionRound& sr : r.rounds) {
    nlohmann::json hs = nlohmann::json::array();
    for (const HypothesisScore& h : sr.hypotheses) {
      nlohmann::json j = {{"name", h.name}, {"plausible", h.evidence.plausible}, {"evidence", h.evidence.findings},
                          {"fitted", h.fitted}, {"accepted", h.accepted}, {"verdict", h.verdict}};
      if (h.fitted) {
        j["where"] = h.where, j["params"] = h.params, j["parameters"] = h.parameters, j["gain"] = h.gain;
        j["criterion_change"] = h.criterion_change;
      }
      hs.push_back(j);
    }
    rounds.push_back({{"hypotheses", hs}});
  }
  return {{"format", kReportFormat},
          {"inputs", r.input_names},
          {"outputs", r.output_names},
          {"Ts", r.Ts},
          {"estimate", ident::sample_range_text(r.split.estimation)},
          {"validate", ident::sample_range_text(r.split.validation)},
          {"model", r.model_source},
          {"residual", r.prediction ? "one-step prediction" : "simulation"},
          {"skipped_start_up", {{"estimation", r.skip_estimation}, {"validation", r.skip_validation}}},
          {"initial_state", r.initial_state_estimated ? "estimated on the validation part" : "zero, start-up skipped"},
          {"baseline", errors_json(r.baseline, r.output_names)},
          {"final", errors_json(r.final, r.output_names)},
          {"effects", effects},
          {"rounds", rounds},
          {"stop_reason", r.stop_reason},
          {"signature_before", signature_to_json(r.signature_before)},
          {"signature_after", signature_to_json(r.signature_after)},
          {"validation_traces",
           {{"measured", columns(r.y_validation, r.output_names)},
            {"baseline", columns(r.y_baseline, r.output_names)},
            {"final", columns(r.y_final, r.output_names)}}},
          {"augmented_model", augmented_model_to_json(r.model)}};
}

nlohmann::json augmented_model_to_json(const AugmentedModel& m) {
  nlohmann::json inputs = nlohmann::json::array(), outputs = nlohmann::json::array(), feedback = nlohmann::json::array();
  nlohmann::json paths = nlohmann::json::array();
  for (const InputStage& s : m.inputs)
    inputs.push_back({{"delay_samples", s.delay}, {"polynomial", vec(s.polynomial)}, {"clip", clip_json(s.clip)},
                      {"play", s.play}});
  for (const Feedback& f : m.feedback)
    feedback.push_back({{"output", f.output}, {"function", to_string(f.function)}, {"offset", f.offset}});
  for (const OutputStage& s : m.outputs) {
    nlohmann::json sin = nlohmann::json::array();
    for (const Sinusoid& w : s.sinusoids) sin.push_back({{"frequency_hz", w.frequency_hz}, {"cosine", w.cosine}, {"sine", w.sine}});
    outputs.push_back({{"lag_pole", s.lag_pole}, {"polynomial", vec(s.polynomial)}, {"clip", clip_json(s.clip)},
                       {"bias", s.bias}, {"drift_per_second", s.drift}, {"sinusoids", sin}, {"play", s.play},
                       {"gain_rate_per_second", s.gain_rate}});
  }
  for (const ParallelPath& p : m.paths)
    paths.push_back({{"input", p.input}, {"output", p.output}, {"model", nlohmann::json::parse(io::model_to_json(p.path))}});
  nlohmann::json correction = nlohmann::json::array();
  for (Index i = 0; i < m.correction.rows(); ++i) correction.push_back(vec(m.correction.row(i).transpose()));
  return {{"format", "ambstudio.augmented_model/1"}, {"core", nlohmann::json::parse(io::model_to_json(m.core))},
          {"inputs", inputs}, {"feedback", feedback}, {"outputs", outputs}, {"paths", paths}, {"prediction_gain", correction}};
}

namespace {
VectorXd polynomial_from(const nlohmann::json& a) {
  const std::vector<double> v = a.get<std::vector<double>>();
  return VectorXd(Eigen::Map<const VectorXd>(v.data(), static_cast<Index>(v.size())));
}

/// "play", "gain_rate_per_second" and "paths" came after the first files of this format: absent = identity.
OutputStage output_stage_from(const nlohmann::json& s) {
  OutputStage o;
  o.lag_pole = s.at("lag_pole").get<double>(), o.polynomial = polynomial_from(s.at("polynomial"));
  o.clip = clip_from(s.at("clip")), o.bias = s.at("bias").get<double>(), o.drift = s.at("drift_per_second").get<double>();
  for (const nlohmann::json& w : s.at("sinusoids"))
    o.sinusoids.push_back({w.at("frequency_hz").get<double>(), w.at("cosine").get<double>(), w.at("sine").get<double>()});
  o.play = s.value("play", 0.0), o.gain_rate = s.value("gain_rate_per_second", 0.0);
  return o;
}
}  // namespace

AugmentedModel augmented_model_from_json(const nlohmann::json& j, const std::string& where) {
  try {
    require(j.value("format", "") == "ambstudio.augmented_model/1", where, "format ambstudio.augmented_model/1 expected");
    AugmentedModel m = AugmentedModel::of(io::parse_model(j.at("core").dump(), where + ": core"));
    m.inputs.clear(), m.outputs.clear();
    for (const nlohmann::json& s : j.at("inputs"))
      m.inputs.push_back({s.at("delay_samples").get<int>(), polynomial_from(s.at("polynomial")), clip_from(s.at("clip")),
                          s.value("play", 0.0)});
    for (const nlohmann::json& f : j.at("feedback")) {
      const std::string fn = f.at("function").get<std::string>();
      require(fn == "cube" || fn == "signed_square", where, "feedback function cube or signed_square expected");
      m.feedback.push_back({f.at("output").get<int>(), fn == "cube" ? FeedbackFunction::Cube : FeedbackFunction::SignedSquare,
                            f.at("offset").get<double>()});
    }
    for (const nlohmann::json& s : j.at("outputs")) m.outputs.push_back(output_stage_from(s));
    for (const nlohmann::json& p : j.value("paths", nlohmann::json::array()))
      m.paths.push_back({p.at("input").get<int>(), p.at("output").get<int>(),
                         io::parse_model(p.at("model").dump(), where + ": parallel path")});
    require(std::all_of(m.inputs.begin(), m.inputs.end(), [](const InputStage& s) { return s.play >= 0; }) &&
                std::all_of(m.outputs.begin(), m.outputs.end(), [](const OutputStage& s) { return s.play >= 0; }),
            where, "a play width must be ≥ 0");
    if (j.contains("prediction_gain") && !j.at("prediction_gain").empty()) {
      const auto rows = j.at("prediction_gain").get<std::vector<std::vector<double>>>();
      m.correction.resize(static_cast<Index>(rows.size()), static_cast<Index>(rows.front().size()));
      for (size_t i = 0; i < rows.size(); ++i) {
        require(rows[i].size() == rows.front().size(), where, "prediction_gain: rows of equal length expected");
        for (size_t k = 0; k < rows[i].size(); ++k) m.correction(static_cast<Index>(i), static_cast<Index>(k)) = rows[i][k];
      }
    }
    simulate(m, MatrixXd::Zero(1, m.num_inputs()), 0, MatrixXd::Zero(m.predicts() ? 1 : 0, m.num_outputs()));  // checks the shapes
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(where + ": " + e.what());
  }
}

}  // namespace ambstudio::discrepancy
