#include "uncertainty/thesis_weight_fit.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::uncertainty {
namespace {

// A real pole or zero at −corner (rad/s), as the factor (1 + s/corner)^±1 of unit DC gain (step 4(b)).
struct Corner {
  double rad_s;
  bool zero;
};

// 20·log10|1 + jω/corner| at every ω: one first-order Bode term, exact (step 2 recalculates the Bode plot;
// the asymptotes only decide where the corner goes).
Eigen::VectorXd first_order_db(const Eigen::VectorXd& omega, double corner) {
  return omega.unaryExpr([corner](double w) { return 10.0 * std::log10(1.0 + (w / corner) * (w / corner)); });
}

// Σ_{i ≤ k} (y_i − ŷ_i)² with ŷ = y_0 + c − c_0: step 4(a)/(d), the fitted function's DC value held at the curve's
// first value (step 3(a)).
double sum_of_squares(const Eigen::VectorXd& y, const Eigen::VectorXd& c, Eigen::Index k) {
  return (y.head(k + 1).array() - y(0) - (c.head(k + 1).array() - c(0))).square().sum();
}

}  // namespace

WeightFit fit_weight_thesis(const MagnitudeData& data, const ThesisWeightFitOptions& options) {
  check_magnitude_data(data, "ETFE");
  require(std::isfinite(options.zero_threshold_db) && options.zero_threshold_db > 0, "zero_threshold_db",
          "is " + format_number(options.zero_threshold_db) + ", expected a finite number of dB > 0");
  require(std::isfinite(options.pole_threshold_db) && options.pole_threshold_db > 0, "pole_threshold_db",
          "is " + format_number(options.pole_threshold_db) + ", expected a finite number of dB > 0");
  require(options.max_proposals >= 1, "max_proposals", "must be at least 1");
  const PeakEnvelope envelope = peak_envelope(data, options.peaks);
  const Eigen::VectorXd& y = envelope.db;  // the piecewise continuous upper bound (footnote 11)
  const Eigen::VectorXd omega = 2.0 * std::numbers::pi * data.frequency_hz;
  const Eigen::Index n = y.size();

  // Step 1: the fitted function is the DC gain y_0 alone. c holds the sum of its first-order terms in dB, so that
  // the fitted magnitude is ŷ = y_0 + c − c_0 (step 3(a): its DC value stays that of the curve, even when a
  // corner lies near the first frequency).
  std::vector<Corner> corners;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  Eigen::Index k = 0;
  int proposals = 0, failures = 0;  // failures: consecutive rejected proposals (footnote 16's n)
  bool finished = false;
  while (proposals < options.max_proposals) {
    // Steps 2–3: from index k upwards, compare the curve with the fit, ε = y − ŷ (step 3(b)); stop at the first
    // sample where ε exceeds the positive threshold (a zero is needed, 3(c)i) or falls below the negative one
    // (a pole, 3(c)ii); otherwise go on to the next frequency (3(d)).
    bool zero = false;
    for (; k < n; ++k) {
      const double eps = y(k) - (y(0) + c(k) - c(0));
      if (eps > options.zero_threshold_db || eps < -options.pole_threshold_db) {
        zero = eps > 0;
        break;
      }
    }
    if (k >= n) {  // step 5: the whole spectrum investigated without an error beyond the thresholds
      finished = true;
      break;
    }
    // Step 4: the new factor at the previous frequency increment (footnote 15), with unit DC gain so that the DC
    // value is kept (4(b)i: K_DC/z₂·(s − z₂), 4(b)ii: K_DC·p₂/(s − p₂)); accepted if it lowers the sum of squares
    // up to the current frequency (4(a), (c)–(e)).
    const double corner = omega(std::max<Eigen::Index>(k - 1, 0));
    const Eigen::VectorXd proposed = c + (zero ? 1.0 : -1.0) * first_order_db(omega, corner);
    ++proposals;
    if (sum_of_squares(y, proposed, k) < sum_of_squares(y, c, k)) {
      c = proposed;
      corners.push_back({corner, zero});
      k = 0;  // 4(e): back to step 2 from the beginning
      failures = 0;
    } else {
      ++failures;  // 4(e): rejected; the search goes on from the next index, k + n + 1 with footnote 16
      k += options.accelerate ? failures + 1 : 1;
    }
  }

  WeightFit fit;
  fit.method = WeightFitMethod::Thesis;
  fit.peaks = options.peaks;
  fit.tol_db = std::max(options.zero_threshold_db, options.pole_threshold_db);
  // W(s) = K_DC·Π(1 + s/z)/Π(1 + s/p) = gain·Π(s + z)/Π(s + p) with gain = K_DC·Πp/Πz (in logs: no overflow).
  double log_gain = y(0) / 20.0 * std::log(10.0) - c(0) / 20.0 * std::log(10.0);
  for (const Corner& q : corners) {
    (q.zero ? fit.weight.zeros : fit.weight.poles).push_back(-q.rad_s);
    log_gain += (q.zero ? -1.0 : 1.0) * std::log(q.rad_s);
  }
  fit.weight.gain = std::exp(log_gain);
  fit.order_num = static_cast<int>(fit.weight.zeros.size());
  fit.order_den = static_cast<int>(fit.weight.poles.size());
  fit.deviation = bound_deviation(data, options.peaks, fit.weight);
  fit.iterations = proposals;
  const Eigen::VectorXd eps = y.array() - (y(0) + c.array() - c(0));
  fit.within_tolerance = finished && eps.maxCoeff() <= options.zero_threshold_db && eps.minCoeff() >= -options.pole_threshold_db;
  fit.description = "section 4.4.3 (thesis): " + std::to_string(envelope.peaks.size()) + " peaks of " +
                    std::to_string(options.peaks) + " log-spaced intervals; thresholds +" +
                    format_number(options.zero_threshold_db) + "/-" + format_number(options.pole_threshold_db) +
                    " dB; " + std::to_string(proposals) + " proposals, " + std::to_string(corners.size()) + " accepted" +
                    (options.accelerate ? " (footnote 16 step acceleration)" : "") +
                    (finished ? "" : "; stopped unfinished at max_proposals");
  return fit;
}

}  // namespace ambstudio::uncertainty
