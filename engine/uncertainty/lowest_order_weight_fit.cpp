#include "uncertainty/lowest_order_weight_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::uncertainty {
namespace {

constexpr double kDbPerLn = 10.0 / std::numbers::ln10;  // 10·log10(x) = kDbPerLn·ln(x)
const double kCornerMargin = std::log(10.0);  // corners within a decade below and above the data
const double kLnZetaMin = std::log(1e-3), kLnZetaMax = std::log(10.0);  // ζ: a sharp mode … roots 400 times apart
constexpr double kTemperatures[] = {2.0, 0.5, 0.1, 0.02};  // soft-max smoothing τ [dB]
constexpr int kBins = 256;  // log-frequency bins of the reduced problem
constexpr int kIterationsPerTemperature = 200;

// One section of unit DC gain: first order 1 + s/ω₀, or second order 1 + 2ζ s/ω₀ + s²/ω₀².
struct Section {
  double omega0;      // rad/s
  double zeta = 0.0;  // second order only (> 0); 0 marks first order
  bool second_order() const { return zeta > 0.0; }
};

// The sections of the poles or of the zeros, second-order ones first, at most one of first order.
struct Group {
  std::vector<Section> sections;
  int roots() const {
    int r = 0;
    for (const Section& s : sections) r += s.second_order() ? 2 : 1;
    return r;
  }
  // One more real root at −ω (exact: a first-order section at a becomes the second-order section with the
  // roots −a and −ω, ω₀ = √(aω), ζ = (a + ω)/(2√(aω)) ≥ 1).
  void insert_real_root(double omega) {
    const auto first = std::find_if(sections.begin(), sections.end(), [](const Section& s) { return !s.second_order(); });
    if (first == sections.end()) {
      sections.push_back({omega});
      return;
    }
    const double a = first->omega0, w0 = std::sqrt(a * omega);
    sections.erase(first);
    sections.insert(sections.begin(), Section{w0, std::min((a + omega) / (2 * w0), 9.99)});
  }
};

struct Candidate {
  Group poles, zeros;
  double over_db = std::numeric_limits<double>::infinity();  // J: the over-bound once the gain covers every sample
  Eigen::VectorXd shape_db;                                   // F at every sample
};

// The fitting problem on the samples: ln ω, the ETFE m and the upper envelope U in dB, and the maps between the
// unconstrained parameters θ and the sections (ln ω₀ = centre + half·tanh θ, ln ζ likewise within its bounds).
struct Problem {
  Eigen::VectorXd log_omega, m, U;
  double centre = 0, half = 0;

  double corner_parameter(double omega0) const {
    return std::atanh(std::clamp((std::log(omega0) - centre) / half, -1 + 1e-12, 1 - 1e-12));
  }
  static double damping_parameter(double zeta) {
    const double mid = (kLnZetaMin + kLnZetaMax) / 2, span = (kLnZetaMax - kLnZetaMin) / 2;
    return std::atanh(std::clamp((std::log(zeta) - mid) / span, -1 + 1e-12, 1 - 1e-12));
  }
  static double damping(double parameter, double* dlog_dparameter) {
    const double mid = (kLnZetaMin + kLnZetaMax) / 2, span = (kLnZetaMax - kLnZetaMin) / 2, u = std::tanh(parameter);
    if (dlog_dparameter) *dlog_dparameter = span * (1 - u * u);
    return std::exp(mid + span * u);
  }

  Eigen::VectorXd parameters(const Candidate& c) const {
    std::vector<double> theta;
    for (const Group* g : {&c.poles, &c.zeros})
      for (const Section& s : g->sections) {
        theta.push_back(corner_parameter(s.omega0));
        if (s.second_order()) theta.push_back(damping_parameter(s.zeta));
      }
    return Eigen::Map<const Eigen::VectorXd>(theta.data(), static_cast<Eigen::Index>(theta.size()));
  }

  // The candidate's sections with parameters θ (in the candidate's layout).
  Candidate with_parameters(const Candidate& layout, const Eigen::VectorXd& theta) const {
    Candidate c = layout;
    Eigen::Index p = 0;
    for (Group* g : {&c.poles, &c.zeros})
      for (Section& s : g->sections) {
        s.omega0 = std::exp(centre + half * std::tanh(theta(p++)));
        if (s.second_order()) s.zeta = damping(theta(p++), nullptr);
      }
    return c;
  }

  // F (dB) at every sample and, if jacobian is given, ∂F/∂θ.
  Eigen::VectorXd shape(const Candidate& layout, const Eigen::VectorXd& theta, Eigen::MatrixXd* jacobian) const {
    const Eigen::Index n = log_omega.size();
    Eigen::VectorXd F = Eigen::VectorXd::Zero(n);
    if (jacobian) jacobian->setZero(n, theta.size());
    Eigen::Index p = 0;
    for (const Group* g : {&layout.poles, &layout.zeros}) {
      const double sign = g == &layout.poles ? -1.0 : 1.0;
      for (const Section& s : g->sections) {
        const double t = std::tanh(theta(p)), log_w0 = centre + half * t, dlogw0 = half * (1 - t * t);
        if (!s.second_order()) {
          for (Eigen::Index k = 0; k < n; ++k) {
            const double r = std::exp(2 * (log_omega(k) - log_w0));  // (ω/ω₀)²
            F(k) += sign * kDbPerLn * std::log1p(r);
            if (jacobian) (*jacobian)(k, p) = sign * kDbPerLn * (-2 * r / (1 + r)) * dlogw0;
          }
          p += 1;
          continue;
        }
        double dlogzeta = 0;
        const double zeta = damping(theta(p + 1), &dlogzeta);
        const double z2 = zeta * zeta;
        for (Eigen::Index k = 0; k < n; ++k) {
          const double r = std::exp(2 * (log_omega(k) - log_w0));
          const double D = (1 - r) * (1 - r) + 4 * z2 * r;  // |1 − (ω/ω₀)² + 2jζω/ω₀|²
          F(k) += sign * kDbPerLn * std::log(D);
          if (jacobian) {
            (*jacobian)(k, p) = sign * kDbPerLn * (4 * r * (1 - r) - 8 * z2 * r) / D * dlogw0;
            (*jacobian)(k, p + 1) = sign * kDbPerLn * 8 * z2 * r / D * dlogzeta;
          }
        }
        p += 2;
      }
    }
    return F;
  }

  // J = max(m − F) + max(F − U), or its soft-max smoothing at temperature tau (> 0), and its gradient.
  double objective(const Candidate& layout, const Eigen::VectorXd& theta, double tau, Eigen::VectorXd* gradient) const {
    Eigen::MatrixXd jac;
    const Eigen::VectorXd F = shape(layout, theta, gradient ? &jac : nullptr);
    const Eigen::VectorXd a = m - F, b = F - U;
    if (tau == 0) return a.maxCoeff() + b.maxCoeff();
    const auto soft = [tau](const Eigen::VectorXd& x, Eigen::VectorXd& weights) {
      const double top = x.maxCoeff();
      weights = ((x.array() - top) / tau).exp();
      const double sum = weights.sum();
      weights /= sum;
      return top + tau * std::log(sum);
    };
    Eigen::VectorXd wa, wb;
    const double J = soft(a, wa) + soft(b, wb);
    if (gradient) *gradient = jac.transpose() * (wb - wa);
    return J;
  }
};

// BFGS with a backtracking (Armijo) line search on the smoothed objective at one temperature. Returns the
// iterations made.
int minimize(const Problem& problem, const Candidate& layout, Eigen::VectorXd& theta, double tau) {
  const Eigen::Index q = theta.size();
  Eigen::VectorXd g;
  double f = problem.objective(layout, theta, tau, &g);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(q, q);  // inverse Hessian estimate
  bool scaled = false;
  int it = 0;
  for (; it < kIterationsPerTemperature; ++it) {
    Eigen::VectorXd step = -H * g;
    if (g.dot(step) >= 0) {  // not a descent direction: restart from the gradient
      H.setIdentity();
      step = -g;
    }
    const double slope = g.dot(step);
    if (!(slope < 0) || g.norm() < 1e-10) break;
    double length = 1.0, f_new = f;
    Eigen::VectorXd theta_new, g_new;
    bool decreased = false;
    for (int halvings = 0; halvings < 40; ++halvings, length *= 0.5) {
      theta_new = theta + length * step;
      f_new = problem.objective(layout, theta_new, tau, &g_new);
      if (std::isfinite(f_new) && f_new <= f + 1e-4 * length * slope) {
        decreased = true;
        break;
      }
    }
    if (!decreased) break;
    const Eigen::VectorXd s = theta_new - theta, y = g_new - g;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      if (!scaled) H *= sy / y.dot(y), scaled = true;
      const Eigen::VectorXd Hy = H * y;
      H += ((sy + y.dot(Hy)) / (sy * sy)) * (s * s.transpose()) - (Hy * s.transpose() + s * Hy.transpose()) / sy;
    }
    const double improvement = f - f_new;
    theta = theta_new, g = g_new, f = f_new;
    if (improvement < 1e-10 * (1 + std::abs(f))) break;
  }
  return it;
}

// The problem on the samples that can bind: in each of kBins bins of log frequency, the sample with the highest
// m (the gain covers it) and the one with the lowest U (the over-bound is largest there), so that the
// optimizer's cost does not grow with the density of a linearly spaced ETFE at high frequencies.
Problem reduced(const Problem& full) {
  const Eigen::Index n = full.log_omega.size();
  const double lo = full.log_omega(0), hi = full.log_omega(n - 1);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < n;) {
    const int bin = std::min(kBins - 1, static_cast<int>(kBins * (full.log_omega(k) - lo) / (hi - lo)));
    Eigen::Index top = k, bottom = k;
    for (; k < n && std::min(kBins - 1, static_cast<int>(kBins * (full.log_omega(k) - lo) / (hi - lo))) == bin; ++k) {
      if (full.m(k) > full.m(top)) top = k;
      if (full.U(k) < full.U(bottom)) bottom = k;
    }
    keep.push_back(std::min(top, bottom));
    if (top != bottom) keep.push_back(std::max(top, bottom));
  }
  Problem r = full;
  const auto pick = [&keep](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(static_cast<Eigen::Index>(keep.size()));
    for (std::size_t i = 0; i < keep.size(); ++i) out(static_cast<Eigen::Index>(i)) = v(keep[i]);
    return out;
  };
  r.log_omega = pick(full.log_omega), r.m = pick(full.m), r.U = pick(full.U);
  return r;
}

// Fits from one start on the reduced problem (the temperatures in turn); the over-bound and shape on all samples.
Candidate refine(const Problem& full, const Problem& fast, const Candidate& start, int& iterations) {
  Eigen::VectorXd theta = fast.parameters(start);
  for (double tau : kTemperatures) iterations += minimize(fast, start, theta, tau);
  Candidate c = full.with_parameters(start, theta);
  c.over_db = full.objective(start, theta, 0.0, nullptr);
  c.shape_db = full.shape(start, theta, nullptr);
  return c;
}

// Real corners spread evenly over the data (in log frequency), poles and zeros alternating from the lowest,
// the poles that have no zero to alternate with at the top.
Candidate spread_start(const Problem& problem, int poles, int zeros) {
  Candidate c;
  const int roots = poles + zeros;
  const double lo = problem.log_omega(0), hi = problem.log_omega(problem.log_omega.size() - 1);
  int placed_zeros = 0, placed_poles = 0;
  for (int i = 0; i < roots; ++i) {
    const double omega = std::exp(lo + (hi - lo) * (i + 0.5) / roots);
    const bool zero = placed_zeros < zeros && (i % 2 == 1 || poles - placed_poles <= 0);
    (zero ? c.zeros : c.poles).insert_real_root(omega);
    (zero ? placed_zeros : placed_poles) += 1;
  }
  return c;
}

// Guard samples beyond the data, out to the corners' bounds: nothing to cover there (m far below), but the
// over-bound holds against the envelope's end values (U is constant beyond the outer samples). Without them a
// lightly damped section placed beyond the data would raise W there unseen: a peak in μ where nothing was
// measured.
void add_guards(Problem& p) {
  constexpr int kGuards = 8;  // per side, log-spaced
  const Eigen::Index n = p.log_omega.size();
  const double floor = p.m.minCoeff() - 1000;
  Eigen::VectorXd w(n + 2 * kGuards), m(n + 2 * kGuards), U(n + 2 * kGuards);
  for (int k = 0; k < kGuards; ++k) {
    const double step = kCornerMargin * (kGuards - k) / kGuards;
    w(k) = p.log_omega(0) - step, m(k) = floor, U(k) = p.U(0);
    w(n + 2 * kGuards - 1 - k) = p.log_omega(n - 1) + step, m(n + 2 * kGuards - 1 - k) = floor, U(n + 2 * kGuards - 1 - k) = p.U(n - 1);
  }
  w.segment(kGuards, n) = p.log_omega, m.segment(kGuards, n) = p.m, U.segment(kGuards, n) = p.U;
  p.log_omega = w, p.m = m, p.U = U;
}

lti::ZeroPoleGain zero_pole_gain(const Problem& problem, const Candidate& c) {
  // W = K·Π zero sections / Π pole sections with K covering every sample: 20·log10 K = max_k(m_k − F_k).
  // A section 1 + s/a = (s + a)/a, 1 + 2ζs/ω₀ + s²/ω₀² = (s² + 2ζω₀s + ω₀²)/ω₀²: gain = K·Π(pole a, ω₀²)/Π(zero …).
  double log_gain = (problem.m - c.shape_db).maxCoeff() / 20.0 * std::numbers::ln10;
  lti::ZeroPoleGain w;
  for (const Group* g : {&c.poles, &c.zeros}) {
    auto& roots = g == &c.poles ? w.poles : w.zeros;
    const double sign = g == &c.poles ? 1.0 : -1.0;
    for (const Section& s : g->sections) {
      if (!s.second_order()) {
        roots.push_back(-s.omega0);
        log_gain += sign * std::log(s.omega0);
        continue;
      }
      log_gain += sign * 2 * std::log(s.omega0);
      if (s.zeta < 1) {
        const double im = s.omega0 * std::sqrt(1 - s.zeta * s.zeta);
        roots.push_back({-s.zeta * s.omega0, im});
        roots.push_back({-s.zeta * s.omega0, -im});
      } else {
        const double big = s.zeta + std::sqrt(s.zeta * s.zeta - 1);  // roots −ω₀·big and −ω₀/big, without cancellation
        roots.push_back(-s.omega0 * big);
        roots.push_back(-s.omega0 / big);
      }
    }
  }
  w.gain = std::exp(log_gain);
  return w;
}

// U at ln ω: linear in ln ω between the samples (guards included), constant beyond them.
double envelope_at(const Problem& p, double w) {
  const Eigen::Index n = p.log_omega.size();
  if (w <= p.log_omega(0)) return p.U(0);
  if (w >= p.log_omega(n - 1)) return p.U(n - 1);
  const Eigen::Index k = std::upper_bound(p.log_omega.data(), p.log_omega.data() + n, w) - p.log_omega.data();
  const double t = (w - p.log_omega(k - 1)) / (p.log_omega(k) - p.log_omega(k - 1));
  return p.U(k - 1) + t * (p.U(k) - p.U(k - 1));
}

// One more sample at ln ω, in order: nothing to cover there (m far below), the envelope interpolated.
void add_sample(Problem& p, double w) {
  const Eigen::Index n = p.log_omega.size();
  const Eigen::Index k = std::upper_bound(p.log_omega.data(), p.log_omega.data() + n, w) - p.log_omega.data();
  const double u = envelope_at(p, w), floor = p.m.minCoeff();
  const auto insert = [k, n](Eigen::VectorXd& v, double value) {
    Eigen::VectorXd r(n + 1);
    r << v.head(k), value, v.tail(n - k);
    v = r;
  };
  insert(p.log_omega, w), insert(p.U, u), insert(p.m, floor);
}

// The search over orders (the lowest n whose best J ≤ tol_db, the zero counts 0 … n at each), on `problem`.
struct SearchResult {
  Candidate chosen;
  int iterations = 0, fits = 0;
};

SearchResult search_orders(const Problem& problem, const Problem& fast, const LowestOrderWeightFitOptions& options, double hi) {
  // best[z]: the best fit with the current number of poles and z zeros.
  std::vector<Candidate> previous, best;
  int iterations = 0, fits = 0;
  std::optional<Candidate> chosen;
  for (int order = 1; order <= options.max_order; ++order) {
    best.assign(order + 1, Candidate{});
    for (int zeros = 0; zeros <= order; ++zeros) {
      std::vector<Candidate> starts;
      if (zeros >= 1 && zeros - 1 < static_cast<int>(previous.size())) {
        // One more pole–zero pair, cancelling, where the previous fit binds: its worst under- and over-bound.
        const Candidate& p = previous[zeros - 1];
        Eigen::Index under = 0, over = 0;
        (problem.m - p.shape_db).maxCoeff(&under);
        (p.shape_db - problem.U).maxCoeff(&over);
        for (const Eigen::Index k : {under, over}) {
          Candidate s = p;
          s.poles.insert_real_root(std::exp(problem.log_omega(k)));
          s.zeros.insert_real_root(std::exp(problem.log_omega(k)));
          starts.push_back(s);
          if (under == over) break;
        }
      }
      if (zeros < static_cast<int>(previous.size())) {  // one more pole, at the top of the data
        Candidate s = previous[zeros];
        s.poles.insert_real_root(std::exp(hi));
        starts.push_back(s);
      }
      if (starts.empty()) starts.push_back(spread_start(problem, order, zeros));  // order 1
      for (const Candidate& s : starts) {
        Candidate c = refine(problem, fast, s, iterations);
        ++fits;
        if (c.over_db < best[zeros].over_db) best[zeros] = std::move(c);
      }
    }
    const auto winner = std::min_element(best.begin(), best.end(),
                                         [](const Candidate& a, const Candidate& b) { return a.over_db < b.over_db; });
    chosen = *winner;
    if (winner->over_db <= options.tol_db) break;
    previous = std::move(best);
  }
  return {*chosen, iterations, fits};
}

// 20·log10|W| − U at the resonance ω₀√(1 − 2ζ²) of each pole pair with ζ < 1/√2, where the samples may not
// look: a lightly damped pair between two samples or beyond the guards rises unseen (a 54 dB spike 0.35 Hz
// below a mismatch ETFE's first line was found this way). The frequencies (ln ω) where it exceeds tol_db.
std::vector<double> unseen_resonances(const Problem& problem, const Candidate& c, double tol_db) {
  const Eigen::VectorXd theta = problem.parameters(c);
  const double gain_db = (problem.m - c.shape_db).maxCoeff();
  std::vector<double> out;
  for (const Section& s : c.poles.sections) {
    if (!s.second_order() || s.zeta >= std::sqrt(0.5)) continue;
    Problem at = problem;
    at.log_omega = Eigen::VectorXd::Constant(1, std::log(s.omega0 * std::sqrt(1 - 2 * s.zeta * s.zeta)));
    const double w = at.log_omega(0);
    if (at.shape(c, theta, nullptr)(0) + gain_db - envelope_at(problem, w) > tol_db) out.push_back(w);
  }
  return out;
}

}  // namespace

WeightFit fit_weight_lowest_order(const MagnitudeData& data, const LowestOrderWeightFitOptions& options) {
  check_magnitude_data(data, "ETFE");
  require(std::isfinite(options.tol_db) && options.tol_db > 0, "tol_db",
          "is " + format_number(options.tol_db) + ", expected a finite number of dB > 0");
  std::string orders = "is ";
  orders += std::to_string(options.max_order);
  require(options.max_order >= 1 && options.max_order <= 20, "max_order", orders + ", expected 1 … 20 poles");
  Problem problem;
  problem.log_omega = (2.0 * std::numbers::pi * data.frequency_hz).array().log();
  problem.m = magnitude_db(data);
  problem.U = upper_envelope(data, options.peaks);
  const double lo = problem.log_omega(0), hi = problem.log_omega(problem.log_omega.size() - 1);
  problem.centre = (lo + hi) / 2;
  problem.half = (hi - lo) / 2 + kCornerMargin;
  add_guards(problem);
  Problem fast = reduced(problem);

  SearchResult found = search_orders(problem, fast, options, hi);
  for (int round = 0; round < 3; ++round) {  // until no pole pair peaks unseen
    const std::vector<double> unseen = unseen_resonances(problem, found.chosen, options.tol_db);
    if (unseen.empty()) break;
    for (const double w : unseen) add_sample(problem, w);
    fast = reduced(problem);
    const SearchResult again = search_orders(problem, fast, options, hi);
    found = {again.chosen, found.iterations + again.iterations, found.fits + again.fits};
  }
  const Candidate* chosen = &found.chosen;
  const int iterations = found.iterations, fits = found.fits;

  WeightFit fit;
  fit.method = WeightFitMethod::LowestOrder;
  fit.peaks = options.peaks;
  fit.tol_db = options.tol_db;
  fit.weight = zero_pole_gain(problem, *chosen);
  fit.order_num = static_cast<int>(fit.weight.zeros.size());
  fit.order_den = static_cast<int>(fit.weight.poles.size());
  fit.deviation = bound_deviation(data, options.peaks, fit.weight);
  fit.within_tolerance = chosen->over_db <= options.tol_db;
  fit.iterations = iterations;
  fit.description = "lowest order meeting " + format_number(options.tol_db) + " dB above the upper envelope of " +
                    std::to_string(options.peaks) + " intervals: " + std::to_string(fit.order_den) + " poles, " +
                    std::to_string(fit.order_num) + " zeros, over-bound " + format_number(chosen->over_db, 3) +
                    " dB (" + std::to_string(fits) + " fits, " + std::to_string(iterations) + " BFGS iterations)" +
                    (fit.within_tolerance ? "" : "; the tolerance is not met at max_order, this is the best there");
  return fit;
}

}  // namespace ambstudio::uncertainty
