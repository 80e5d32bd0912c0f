#pragma once
// A fitted uncertainty weight W(s) and how well it bounds the ETFE it was fitted to (reference section 4.4.3),
// and the one entry point the CLI's `weights` and a GUI dock call: fit_weight with a method.
//
// Both fitters are scored on the same two numbers, over every sample k of the ETFE E:
//   max_under_db = max_k (20·log10|E_k| − 20·log10|W(jω_k)|)⁺   how far W falls below a measured sample
//                                                                 (0: W covers every sample, as (4.20) asks);
//   max_over_db  = max_k (20·log10|W(jω_k)| − U_k)⁺               how far W rises above the upper envelope U,
// where U (upper_envelope in peak_envelope.hpp) joins the highest sample of each log-spaced interval by straight
// lines and is raised to every sample above them: how close a smooth bound can come to the data at the
// resolution of the intervals. The thesis fitter's own target, the peak curve P of section 4.4.3's steps 1–5,
// differs from U only in being pinned to the first and last samples; max_envelope_error_db measures against P.
#include <nlohmann/json.hpp>
#include <string>

#include "lti/state_space.hpp"
#include "lti/transfer_function.hpp"
#include "uncertainty/magnitude_data.hpp"
#include "uncertainty/peak_envelope.hpp"

namespace ambstudio::uncertainty {

enum class WeightFitMethod {
  Thesis,       ///< section 4.4.3's algorithm (thesis_weight_fit.hpp): real poles and zeros from Bode asymptotes
  LowestOrder,  ///< the lowest-order minimum-phase over-bound (lowest_order_weight_fit.hpp)
};

/// How far a weight is from the data, as defined above, and where.
struct BoundDeviation {
  double max_under_db = 0.0;
  double under_frequency_hz = 0.0;  ///< where max_under_db occurs (the first sample if W covers all)
  double max_over_db = 0.0;
  double over_frequency_hz = 0.0;
  /// max_k |20·log10|W(jω_k)| − P_k| against the peak curve P itself: the thesis's own criterion (step 3(b)).
  double max_envelope_error_db = 0.0;
};

struct WeightFit {
  WeightFitMethod method = WeightFitMethod::LowestOrder;
  /// W(s) = gain·Π(s − zeros)/Π(s − poles), continuous, zeros and poles in rad/s, all in the open left half
  /// plane (stable and minimum phase), gain > 0.
  lti::ZeroPoleGain weight;
  int order_num = 0;  ///< zeros
  int order_den = 0;  ///< poles (the states of a realization)
  BoundDeviation deviation;
  double tol_db = 0.0;            ///< the tolerance asked for
  /// Lowest-order: max_over_db ≤ tol_db (max_under_db is 0 by construction). Thesis: the thesis's criterion held
  /// at every sample (−pole threshold ≤ P_k − W_k ≤ zero threshold) and the search ended by itself.
  bool within_tolerance = false;
  int iterations = 0;  ///< thesis: proposed poles and zeros; lowest-order: optimizer iterations over all fits
  int peaks = 0;       ///< intervals of the peak envelope
  std::string description;  ///< how it was obtained, in words
};

/// 20·log10|W(j2πf)| at each frequency, factor by factor (no polynomial is formed, so no overflow).
Eigen::VectorXd weight_magnitude_db(const lti::ZeroPoleGain& weight, const Eigen::VectorXd& frequency_hz);

/// The deviations defined at the top of this file, with envelopes of `peaks` intervals.
BoundDeviation bound_deviation(const MagnitudeData& data, int peaks, const lti::ZeroPoleGain& weight);

struct WeightFitOptions {
  WeightFitMethod method = WeightFitMethod::LowestOrder;
  /// Thesis: both thresholds of step 3(c), as the ±3 dB of figure 4.8. Lowest-order: the largest over-bound
  /// accepted before the order is raised. > 0.
  double tol_db = 3.0;
  int peaks = 12;      ///< intervals of the peak envelope (section 4.4.3 uses twelve); ≥ 1
  int max_order = 8;   ///< lowest-order: the most poles tried, 1 … 20
};

/// Fits with the chosen method after checking the data (check_magnitude_data) and the options (InvalidInput
/// naming the option: tol_db ≤ 0 or not finite, peaks < 1, max_order outside 1 … 20).
WeightFit fit_weight(const MagnitudeData& data, const WeightFitOptions& options);

/// "thesis" or "lowest-order"; InvalidInput naming the text and the choices otherwise.
WeightFitMethod weight_fit_method_from_string(const std::string& text);
const char* to_string(WeightFitMethod method);

/// The weight as a state-space model (a cascade of sections, lti::to_state_space), input "u", output "w",
/// meta: method, orders, deviations, description. NumericalFailure if W is improper (more zeros than poles,
/// which the thesis fitter can give for an ETFE that rises at its end): it has no state-space model.
lti::StateSpace weight_state_space(const WeightFit& fit);

inline constexpr const char* kWeightsFormat = "ambstudio.weights/1";

/// format, method, order_num, order_den, max_under_db, under_frequency_hz, max_over_db, over_frequency_hz,
/// max_envelope_error_db, tol_db, within_tolerance, proper, gain, zeros and poles ([re, im] in rad/s),
/// iterations, peaks, description (engine/uncertainty/README.md).
nlohmann::json weight_fit_to_json(const WeightFit& fit);

}  // namespace ambstudio::uncertainty
