#include "uncertainty/weight_fit.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "uncertainty/lowest_order_weight_fit.hpp"
#include "uncertainty/thesis_weight_fit.hpp"

namespace ambstudio::uncertainty {
namespace {

nlohmann::json roots_json(const std::vector<std::complex<double>>& roots) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto r : roots) a.push_back({r.real(), r.imag()});
  return a;
}

}  // namespace

Eigen::VectorXd weight_magnitude_db(const lti::ZeroPoleGain& weight, const Eigen::VectorXd& frequency_hz) {
  Eigen::VectorXd db(frequency_hz.size());
  for (Eigen::Index k = 0; k < frequency_hz.size(); ++k) {
    const std::complex<double> s(0.0, 2.0 * std::numbers::pi * frequency_hz(k));
    double v = 20.0 * std::log10(std::abs(weight.gain));
    for (const auto z : weight.zeros) v += 20.0 * std::log10(std::abs(s - z));
    for (const auto p : weight.poles) v -= 20.0 * std::log10(std::abs(s - p));
    db(k) = v;
  }
  return db;
}

BoundDeviation bound_deviation(const MagnitudeData& data, int peaks, const lti::ZeroPoleGain& weight) {
  const Eigen::VectorXd w = weight_magnitude_db(weight, data.frequency_hz), m = magnitude_db(data);
  const Eigen::VectorXd under = m - w, over = w - upper_envelope(data, peaks);
  BoundDeviation d;
  Eigen::Index k = 0;
  d.max_under_db = std::max(0.0, under.maxCoeff(&k));
  d.under_frequency_hz = data.frequency_hz(d.max_under_db > 0 ? k : 0);
  d.max_over_db = std::max(0.0, over.maxCoeff(&k));
  d.over_frequency_hz = data.frequency_hz(d.max_over_db > 0 ? k : 0);
  d.max_envelope_error_db = (w - peak_envelope(data, peaks).db).cwiseAbs().maxCoeff();
  return d;
}

WeightFit fit_weight(const MagnitudeData& data, const WeightFitOptions& options) {
  check_magnitude_data(data, "ETFE");
  require(std::isfinite(options.tol_db) && options.tol_db > 0, "tol_db",
          "is " + format_number(options.tol_db) + ", expected a finite number of dB > 0");
  if (options.method == WeightFitMethod::Thesis) {
    ThesisWeightFitOptions t;
    t.peaks = options.peaks;
    t.zero_threshold_db = t.pole_threshold_db = options.tol_db;
    return fit_weight_thesis(data, t);
  }
  LowestOrderWeightFitOptions l;
  l.peaks = options.peaks;
  l.tol_db = options.tol_db;
  l.max_order = options.max_order;
  return fit_weight_lowest_order(data, l);
}

WeightFitMethod weight_fit_method_from_string(const std::string& text) {
  if (text == "thesis") return WeightFitMethod::Thesis;
  if (text == "lowest-order") return WeightFitMethod::LowestOrder;
  throw InvalidInput("method: unknown weight fitter '" + text + "' (expected thesis or lowest-order)");
}

const char* to_string(WeightFitMethod method) {
  return method == WeightFitMethod::Thesis ? "thesis" : "lowest-order";
}

lti::StateSpace weight_state_space(const WeightFit& fit) {
  if (fit.order_num > fit.order_den) {
    std::string what = "the ";
    what += to_string(fit.method);
    what += " weight has ";
    what += std::to_string(fit.order_num);
    what += " zeros and only ";
    what += std::to_string(fit.order_den);
    what += " poles: it is improper and has no state-space model (the lowest-order fitter's weights are always proper)";
    throw NumericalFailure(what);
  }
  lti::StateSpace sys = lti::to_state_space(fit.weight);
  sys.set_input_names({"u"});
  sys.set_output_names({"w"});
  sys.meta = {{"method", to_string(fit.method)},
              {"order_num", std::to_string(fit.order_num)},
              {"order_den", std::to_string(fit.order_den)},
              {"max_under_db", format_number(fit.deviation.max_under_db)},
              {"max_over_db", format_number(fit.deviation.max_over_db)},
              {"tol_db", format_number(fit.tol_db)},
              {"description", fit.description}};
  return sys;
}

nlohmann::json weight_fit_to_json(const WeightFit& fit) {
  const BoundDeviation& d = fit.deviation;
  return {{"format", kWeightsFormat},
          {"method", to_string(fit.method)},
          {"order_num", fit.order_num},
          {"order_den", fit.order_den},
          {"max_under_db", d.max_under_db},
          {"under_frequency_hz", d.under_frequency_hz},
          {"max_over_db", d.max_over_db},
          {"over_frequency_hz", d.over_frequency_hz},
          {"max_envelope_error_db", d.max_envelope_error_db},
          {"tol_db", fit.tol_db},
          {"within_tolerance", fit.within_tolerance},
          {"proper", fit.order_num <= fit.order_den},
          {"gain", fit.weight.gain},
          {"zeros", roots_json(fit.weight.zeros)},
          {"poles", roots_json(fit.weight.poles)},
          {"iterations", fit.iterations},
          {"peaks", fit.peaks},
          {"description", fit.description}};
}

}  // namespace ambstudio::uncertainty
