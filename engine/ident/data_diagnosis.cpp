#include "ident/data_diagnosis.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "ident/identify.hpp"
#include "ident/validation.hpp"
#include "lti/analysis.hpp"
#include "lti/conversions.hpp"
#include "stats/fit_measures.hpp"
#include "stats/moments.hpp"

namespace ambstudio::ident {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string count_text(Index n) { return std::to_string(n); }

// "u3": the name of an unnamed signal (appended piecewise: GCC 12's -Wrestrict misfires on "literal" + string).
std::string default_name(const char* stem, Index i) {
  std::string s = stem;
  s += count_text(i + 1);
  return s;
}

std::string quoted_name(const std::vector<std::string>& names, Index i, bool input) {
  std::string s = input ? "input " : "output ";
  if (i < static_cast<Index>(names.size())) {
    s += "'";
    s += names[std::size_t(i)];
    s += "'";
  } else {
    s += count_text(i + 1);
  }
  return s;
}

void check_signal(const VectorXd& x, const std::string& name) {
  for (Index k = 0; k < x.size(); ++k)
    if (!std::isfinite(x(k))) {
      std::string what = "sample ";
      what += count_text(k);
      what += std::isnan(x(k)) ? " is NaN" : " is infinite";
      what += "; the diagnosis needs finite values throughout";
      throw InvalidInput(name + ": " + what);
    }
  require(x.maxCoeff() > x.minCoeff(), name,
          "is constant; the run test and the gains (3.8), (3.9) need a signal that varies");
}

// A segment that is constant has no skewness or kurtosis (table 3.1): the run test cannot be made.
void check_segments(const VectorXd& x, Index length, int segments, const std::string& name) {
  for (int s = 0; s < segments; ++s) {
    const auto seg = x.segment(s * length, length);
    if (seg.maxCoeff() > seg.minCoeff()) continue;
    std::string what = "is constant over samples ";
    what += count_text(s * length);
    what += ":";
    what += count_text((s + 1) * length);
    what += " (run-test segment ";
    what += std::to_string(s + 1);
    what += "), where its skewness and kurtosis are undefined: use fewer --segments";
    throw InvalidInput(name + ": " + what);
  }
}

void check_options(const DiagnosisOptions& o) {
  require(o.run_test.segments >= 4 && o.run_test.segments % 2 == 0, "segments",
          "the run test needs an even number of segments >= 4 (the reference uses 60)");
  require(std::isfinite(o.run_test.significance) && o.run_test.significance > 0 && o.run_test.significance < 1,
          "significance", "must lie strictly between 0 and 1");
  require(o.window >= 0, "window", "must be a number of samples >= 8 (0: the run test's segment length)");
  require(std::isfinite(o.min_r2) && o.min_r2 <= 1, "min_r2", "must be a finite fraction <= 1");
  require(std::isfinite(o.gain_tolerance) && o.gain_tolerance > 0, "gain_tolerance", "must be finite and > 0");
  require(std::isfinite(o.estimation_fraction) && o.estimation_fraction > 0 && o.estimation_fraction < 1,
          "estimation_fraction", "must lie strictly between 0 and 1");
}

void check_data(const IdentificationData& d, const DiagnosisOptions& o) {
  require(d.u.cols() >= 1, "inputs", "name at least one input signal");
  require(d.y.cols() >= 1, "outputs", "name at least one output signal");
  require(d.u.rows() == d.y.rows(), "data", "inputs and outputs have different numbers of samples");
  require(std::isfinite(d.Ts) && d.Ts > 0, "data", "the sampling period must be finite and > 0");
  for (Index c = 0; c < d.u.cols(); ++c) check_signal(d.u.col(c), quoted_name(d.input_names, c, true));
  for (Index c = 0; c < d.y.cols(); ++c) check_signal(d.y.col(c), quoted_name(d.output_names, c, false));
  const Index n = d.samples(), per_segment = n / o.run_test.segments;
  if (per_segment >= 8)
    for (int input = 1; input >= 0; --input)
      for (Index c = 0; c < (input ? d.u : d.y).cols(); ++c)
        check_segments((input ? d.u : d.y).col(c), per_segment, o.run_test.segments,
                       quoted_name(input ? d.input_names : d.output_names, c, input));
  if (per_segment < 8) {
    std::string what = count_text(n);
    what += " samples give ";
    what += count_text(per_segment);
    what += " per segment for ";
    what += count_text(o.run_test.segments);
    what += " segments; the run test needs at least 8 per segment (section 3.1.2 advises about 1000), i.e. ";
    what += count_text(8 * Index(o.run_test.segments));
    what += " samples";
    throw InvalidInput("segments: " + what);
  }
  if (o.window > 0) {
    std::string what = count_text(n);
    what += " samples hold ";
    what += count_text(n / o.window);
    what += " windows of ";
    what += count_text(o.window);
    what += " samples; the windowed gain (3.9) needs windows of at least 8 samples and at least 4 of them";
    require(o.window >= 8 && n / o.window >= 4, "window", what);
  }
}

// (3.9) for one pair, with the run test of section 3.1.2 applied to the gain sequence about the whole
// record's gain (steps 3–4 with the gain in place of a moment).
GainTrack gain_track(const IdentificationData& d, Index j, Index i, Index window, const stats::RunTestOptions& rt) {
  const Index windows = d.samples() / window, used = windows * window;
  const VectorXd u = d.u.col(j).head(used), y = d.y.col(i).head(used);
  for (Index k = 0; k < windows; ++k)
    if (!(u.segment(k * window, window).maxCoeff() > u.segment(k * window, window).minCoeff())) {
      std::string what = "is constant over samples ";
      what += count_text(k * window);
      what += ":";
      what += count_text((k + 1) * window);
      what += " (window ";
      what += count_text(k + 1);
      what += "); the windowed gain (3.9) divides by its spread there: choose a longer --window";
      throw InvalidInput(quoted_name(d.input_names, j, true) + ": " + what);
    }
  GainTrack t;
  t.input = j < Index(d.input_names.size()) ? d.input_names[std::size_t(j)] : default_name("u", j);
  t.output = i < Index(d.output_names.size()) ? d.output_names[std::size_t(i)] : default_name("y", i);
  t.gain = stats::windowed_gain(u, y, window);
  t.whole_record = std::sqrt(stats::variance(y) / stats::variance(u));
  t.count = stats::count_runs(t.gain, t.whole_record);
  if (t.count.above > 0 && t.count.below > 0) {
    t.interval = stats::run_acceptance_interval(t.count.above, t.count.below, rt.significance);
    t.steady = t.count.runs >= t.interval.lower && t.count.runs <= t.interval.upper;
  }  // else every window on one side of the whole-record gain: not steady
  return t;
}

std::string range_text(const SampleRange& r) { return sample_range_text(r); }

LinearityMeasures given_model(const IdentificationData& d, const lti::StateSpace& model) {
  LinearityMeasures m;
  m.source = ModelSource::Given;
  lti::StateSpace g = model;
  if (model.is_discrete()) {
    std::string what = "is sampled every ";
    what += format_number(model.Ts());
    what += " s, the data every ";
    what += format_number(d.Ts);
    what += " s; resample one of them";
    require(std::abs(model.Ts() - d.Ts) <= 1e-9 * d.Ts, "model", what);
    m.description = "given (discrete)";
  } else {
    g = lti::c2d(model, d.Ts);  // the data's samples are held between sampling instants (ZOH)
    m.description = "given (continuous, discretised with a zero-order hold at the data's Ts)";
  }
  if (g.num_inputs() != d.u.cols() || g.num_outputs() != d.y.cols()) {
    std::string what = "has ";
    what += std::to_string(g.num_inputs());
    what += " inputs and ";
    what += std::to_string(g.num_outputs());
    what += " outputs, the data ";
    what += count_text(d.u.cols());
    what += " and ";
    what += count_text(d.y.cols());
    throw InvalidInput("model: " + what);
  }
  m.order = g.num_states();
  m.evaluated = {0, d.samples()};
  // Section 3.1.3: R² (3.6) is for stable models; an unstable one's simulation diverges from any data.
  if (!lti::is_stable(g)) {
    m.measured = false;
    m.reason = "the given model is unstable: its simulation cannot measure R2 (3.7) or the gain measure (3.8)";
    return m;
  }
  InnovationsModel im{g, MatrixXd::Zero(g.num_states(), g.num_outputs()), MatrixXd::Identity(g.num_outputs(), g.num_outputs())};
  const CompareResult c = compare(im, d.u, d.y);
  m.x0 = c.x0;
  m.y_model = c.y_model;
  m.r2_all = c.r2_all;
  m.r2 = c.r2;
  return m;
}

LinearityMeasures fitted_model(const IdentificationData& d, const DiagnosisOptions& o) {
  const DataSplit s = split_by_fraction(d.samples(), o.estimation_fraction);
  IdentificationRequest r;
  r.method = Method::N4sid;
  r.order = 0;  // proposed at the largest singular-value gap
  r.cancel = o.cancel;
  if (o.progress) r.progress = [&](double f, const std::string& m) { o.progress(0.2 + 0.7 * f, m); };
  LinearityMeasures m;
  m.source = ModelSource::Fitted;
  m.evaluated = s.validation;
  // The identification validates an unstable model by its one-step prediction, which measures nothing of
  // (3.7)/(3.8); a closed-loop AMB's current-to-position plant is unstable (section 3.6).
  const char* unstable =
      ": unstable, so its simulation cannot measure R2 (3.7) or the gain measure (3.8); give a stable model of the "
      "data (e.g. the closed loop from its excitation)";
  std::optional<IdentificationResult> fit;
  std::string fitted = "n4sid on samples ";
  fitted += range_text(s.estimation);
  try {
    fit = identify(d.slice(s.estimation.begin, s.estimation.end), d.slice(s.validation.begin, s.validation.end), r);
  } catch (const NumericalFailure&) {  // a model judged stable whose simulation still diverges over the record
    m.measured = false, m.description = fitted, m.reason = "the model fitted to the data" + std::string(unstable);
    return m;
  }
  const IdentificationResult& res = *fit;
  fitted = "n4sid order ";
  fitted += std::to_string(res.order);
  fitted += " on samples ";
  fitted += range_text(s.estimation);
  m.description = fitted;
  m.order = res.order;
  if (!res.stable) {
    m.measured = false, m.reason = "the model fitted to the data" + std::string(unstable);
    return m;
  }
  m.x0 = res.validation.x0;
  m.y_model = res.validation.y_model;
  m.r2_all = res.validation.r2_all;
  m.r2 = res.validation.r2;
  return m;
}

void progress(const DiagnosisOptions& o, double f, const char* message) {
  o.cancel.throw_if_cancelled();
  if (o.progress) o.progress(f, message);
}

}  // namespace

const char* moment_name(int order, stats::MomentKind kind) {
  static const char* classical[] = {"mean", "variance", "skewness", "kurtosis"};
  static const char* robust[] = {"median", "iqr", "bowley", "moors"};
  require(order >= 1 && order <= 4, "moment", "order must be 1 … 4");
  return (kind == stats::MomentKind::Robust ? robust : classical)[order - 1];
}

DataDiagnosis diagnose(const IdentificationData& data, const std::optional<lti::StateSpace>& model,
                       const DiagnosisOptions& o) {
  check_options(o);
  check_data(data, o);
  DataDiagnosis d;
  d.samples = data.samples();
  d.Ts = data.Ts;
  d.input_names = data.input_names;
  d.output_names = data.output_names;
  d.run_test = o.run_test;
  d.min_r2 = o.min_r2;
  d.gain_tolerance = o.gain_tolerance;
  d.estimation_fraction = o.estimation_fraction;
  d.segment_samples = d.samples / o.run_test.segments;
  d.window = o.window > 0 ? o.window : d.segment_samples;

  progress(o, 0.0, "run test");
  d.signals_stationary = true;
  for (int input = 1; input >= 0; --input) {
    const MatrixXd& x = input ? data.u : data.y;
    for (Index c = 0; c < x.cols(); ++c) {
      const auto& names = input ? data.input_names : data.output_names;
      SignalStationarity s;
      s.input = input;
      s.name = c < Index(names.size()) ? names[std::size_t(c)] : default_name(input ? "u" : "y", c);
      s.test = stats::stationarity_test(x.col(c), o.run_test);
      d.signals_stationary = d.signals_stationary && s.test.verdict == stats::StationarityVerdict::Stationary;
      d.signals.push_back(std::move(s));
    }
  }

  progress(o, 0.1, "windowed gain");
  d.gain_steady = true;
  for (Index i = 0; i < data.y.cols(); ++i)
    for (Index j = 0; j < data.u.cols(); ++j) {
      d.gains.push_back(gain_track(data, j, i, d.window, o.run_test));
      d.gain_steady = d.gain_steady && d.gains.back().steady;
    }
  d.stationary = d.signals_stationary && d.gain_steady;

  progress(o, 0.2, model ? "simulating the model" : "fitting an LTI model");
  d.linearity = model ? given_model(data, *model) : fitted_model(data, o);
  const MatrixXd y = data.y.middleRows(d.linearity.evaluated.begin, d.linearity.evaluated.size());
  const double high = 1 + o.gain_tolerance, low = 1 / high;
  d.linear = d.linearity.measured && d.linearity.r2_all >= o.min_r2;
  if (d.linearity.measured) d.linearity.gain_measure.resize(y.cols());
  for (Index i = 0; i < d.linearity.gain_measure.size(); ++i) {
    const double g = stats::gain_measure(y.col(i), d.linearity.y_model.col(i));  // (3.8)
    d.linearity.gain_measure(i) = g;
    d.linear = d.linear && g >= low && g <= high;
  }
  progress(o, 1.0, "done");
  return d;
}

// ---- JSON ----

namespace {

const char* verdict_name(stats::StationarityVerdict v) {
  return v == stats::StationarityVerdict::Stationary      ? "stationary"
         : v == stats::StationarityVerdict::NonStationary ? "non-stationary"
                                                          : "tie";
}

std::vector<double> std_vector(const VectorXd& v) { return {v.data(), v.data() + v.size()}; }

nlohmann::json runs_json(const stats::RunCount& c, const stats::RunInterval& iv) {
  return {{"runs", c.runs}, {"above", c.above}, {"below", c.below}, {"lower", iv.lower}, {"upper", iv.upper}};
}

template <class T>
T field(const nlohmann::json& j, const char* key, const std::string& where) {
  require(j.is_object() && j.contains(key), where, std::string("missing field '") + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InvalidInput(where + "." + key + ": has the wrong type");
  }
}

VectorXd vector_field(const nlohmann::json& j, const char* key, const std::string& where) {
  const std::vector<double> v = field<std::vector<double>>(j, key, where);
  return Eigen::Map<const VectorXd>(v.data(), Index(v.size()));
}

void read_runs(const nlohmann::json& j, stats::RunCount& c, stats::RunInterval& iv, const std::string& where) {
  c.runs = field<int>(j, "runs", where), c.above = field<int>(j, "above", where), c.below = field<int>(j, "below", where);
  iv.lower = field<int>(j, "lower", where), iv.upper = field<int>(j, "upper", where);
}

}  // namespace

nlohmann::json diagnosis_to_json(const DataDiagnosis& d) {
  using nlohmann::json;
  const stats::MomentKind kind = d.run_test.kind;
  json signals = json::array();
  for (const SignalStationarity& s : d.signals) {
    json moments = json::array();
    for (const stats::RunTestResult& t : s.test.tests) {
      json m = runs_json(t.count, t.interval);
      m["moment"] = moment_name(t.order, kind);
      m["stationary"] = t.stationary;
      moments.push_back(std::move(m));
    }
    signals.push_back({{"name", s.name}, {"role", s.input ? "input" : "output"}, {"verdict", verdict_name(s.test.verdict)},
                       {"votes_stationary", s.test.votes_stationary}, {"moments", std::move(moments)}});
  }
  json tracks = json::array();
  for (const GainTrack& t : d.gains) {
    json g = runs_json(t.count, t.interval);
    g.update({{"input", t.input}, {"output", t.output}, {"gain", std_vector(t.gain)}, {"whole_record", t.whole_record},
              {"steady", t.steady}, {"min", t.gain.minCoeff()}, {"max", t.gain.maxCoeff()}});
    tracks.push_back(std::move(g));
  }
  const Index windows = d.gains.empty() ? 0 : d.gains.front().gain.size();
  std::vector<double> centres;
  for (Index k = 0; k < windows; ++k) centres.push_back((double(k) + 0.5) * double(d.window) * d.Ts);
  const LinearityMeasures& l = d.linearity;
  return {{"format", kDiagnosisFormat},
          {"stationary", d.stationary},
          {"linear", l.measured ? json(d.linear) : json()},
          {"signals_stationary", d.signals_stationary},
          {"gain_steady", d.gain_steady},
          {"samples", d.samples},
          {"rate_hz", 1.0 / d.Ts},
          {"duration_s", double(d.samples) * d.Ts},
          {"inputs", d.input_names},
          {"outputs", d.output_names},
          {"thresholds",
           {{"segments", d.run_test.segments},
            {"significance", d.run_test.significance},
            {"moments", kind == stats::MomentKind::Robust ? "robust" : "classical"},
            {"window", d.window},
            {"min_r2", d.min_r2},
            {"gain_tolerance", d.gain_tolerance},
            {"estimation_fraction", d.estimation_fraction}}},
          {"run_test", {{"segments", d.run_test.segments}, {"segment_samples", d.segment_samples}, {"signals", signals}}},
          {"windowed_gain",
           {{"window", d.window}, {"window_s", double(d.window) * d.Ts}, {"time_s", centres}, {"tracks", tracks}}},
          {"linearity",
           {{"measured", l.measured},
            {"reason", l.measured ? json() : json(l.reason)},
            {"model", l.source == ModelSource::Given ? "given" : "fitted"},
            {"description", l.description},
            {"order", l.order},
            {"evaluated", sample_range_text(l.evaluated)},
            {"r2_all", l.measured ? json(l.r2_all) : json()},
            {"r2", std_vector(l.r2)},
            {"gain_measure", std_vector(l.gain_measure)}}}};
}

DataDiagnosis diagnosis_from_json(const nlohmann::json& j, const std::string& where) {
  require(j.is_object() && j.contains("format") && j["format"].is_string() && j["format"] == kDiagnosisFormat,
          where + ": format",
          std::string("expected \"") + kDiagnosisFormat + "\" (a report of ambstudio-cli diagnose)");
  DataDiagnosis d;
  d.stationary = field<bool>(j, "stationary", where);
  d.linear = j.contains("linear") && j["linear"].is_boolean() && j["linear"].get<bool>();
  d.signals_stationary = field<bool>(j, "signals_stationary", where);
  d.gain_steady = field<bool>(j, "gain_steady", where);
  d.samples = field<Index>(j, "samples", where);
  const double rate = field<double>(j, "rate_hz", where);
  require(std::isfinite(rate) && rate > 0, where + ".rate_hz", "must be finite and > 0");
  d.Ts = 1.0 / rate;
  d.input_names = field<std::vector<std::string>>(j, "inputs", where);
  d.output_names = field<std::vector<std::string>>(j, "outputs", where);
  const std::string th = where + ".thresholds";
  const nlohmann::json& t = field<nlohmann::json>(j, "thresholds", where);
  d.run_test.segments = field<int>(t, "segments", th);
  d.run_test.significance = field<double>(t, "significance", th);
  d.run_test.kind = field<std::string>(t, "moments", th) == "robust" ? stats::MomentKind::Robust : stats::MomentKind::Classical;
  d.window = field<Index>(t, "window", th);
  d.min_r2 = field<double>(t, "min_r2", th);
  d.gain_tolerance = field<double>(t, "gain_tolerance", th);
  d.estimation_fraction = field<double>(t, "estimation_fraction", th);
  const std::string rw = where + ".run_test";
  const nlohmann::json& rt = field<nlohmann::json>(j, "run_test", where);
  d.segment_samples = field<Index>(rt, "segment_samples", rw);
  for (const nlohmann::json& s : field<nlohmann::json>(rt, "signals", rw)) {
    const std::string sw = rw + ".signals";
    SignalStationarity st;
    st.name = field<std::string>(s, "name", sw);
    st.input = field<std::string>(s, "role", sw) == "input";
    const std::string v = field<std::string>(s, "verdict", sw);
    st.test.verdict = v == "stationary"       ? stats::StationarityVerdict::Stationary
                      : v == "non-stationary" ? stats::StationarityVerdict::NonStationary
                                              : stats::StationarityVerdict::Tie;
    st.test.votes_stationary = field<int>(s, "votes_stationary", sw);
    const nlohmann::json& moments = field<nlohmann::json>(s, "moments", sw);
    require(moments.is_array() && moments.size() == 4, sw + ".moments", "expected the four moments");
    for (int k = 0; k < 4; ++k) {
      stats::RunTestResult& r = st.test.tests[std::size_t(k)];
      r.order = k + 1;
      read_runs(moments[std::size_t(k)], r.count, r.interval, sw + ".moments");
      r.stationary = field<bool>(moments[std::size_t(k)], "stationary", sw + ".moments");
    }
    d.signals.push_back(std::move(st));
  }
  const std::string gw = where + ".windowed_gain";
  const nlohmann::json& wg = field<nlohmann::json>(j, "windowed_gain", where);
  for (const nlohmann::json& g : field<nlohmann::json>(wg, "tracks", gw)) {
    GainTrack tr;
    tr.input = field<std::string>(g, "input", gw + ".tracks");
    tr.output = field<std::string>(g, "output", gw + ".tracks");
    tr.gain = vector_field(g, "gain", gw + ".tracks");
    require(tr.gain.size() > 0 && tr.gain.allFinite(), gw + ".tracks.gain", "expected finite gains, one per window");
    tr.whole_record = field<double>(g, "whole_record", gw + ".tracks");
    tr.steady = field<bool>(g, "steady", gw + ".tracks");
    read_runs(g, tr.count, tr.interval, gw + ".tracks");
    d.gains.push_back(std::move(tr));
  }
  const std::string lw = where + ".linearity";
  const nlohmann::json& l = field<nlohmann::json>(j, "linearity", where);
  d.linearity.measured = field<bool>(l, "measured", lw);
  if (!d.linearity.measured) d.linearity.reason = field<std::string>(l, "reason", lw);
  d.linearity.source = field<std::string>(l, "model", lw) == "given" ? ModelSource::Given : ModelSource::Fitted;
  d.linearity.description = field<std::string>(l, "description", lw);
  d.linearity.order = field<int>(l, "order", lw);
  d.linearity.evaluated = parse_sample_range(field<std::string>(l, "evaluated", lw), lw + ".evaluated");
  if (d.linearity.measured) d.linearity.r2_all = field<double>(l, "r2_all", lw);
  d.linearity.r2 = vector_field(l, "r2", lw);
  d.linearity.gain_measure = vector_field(l, "gain_measure", lw);
  return d;
}

}  // namespace ambstudio::ident
