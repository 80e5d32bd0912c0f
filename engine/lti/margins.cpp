#include "lti/margins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/errors.hpp"
#include "lti/analysis.hpp"
#include "lti/conversions.hpp"
#include "lti/frequency_response.hpp"
#include "lti/interconnect.hpp"
#include "lti/norms.hpp"

namespace ambstudio::lti {
namespace {

using cd = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A zero z of L(s) − L(−s) is a phase-crossover candidate if |Re z| ≤ kAxisTolerance·|z| (loose: each
// candidate is polished and then confirmed by |Im L| ≤ kRealTolerance·|L|).
constexpr double kAxisTolerance = 1e-6;
constexpr double kRealTolerance = 1e-8;

// The loop as a continuous system, and how its frequencies (rad/s) map back to hertz. Discrete loops go
// through z = (1 + s)/(1 − s): L(e^{jθ}) = Lc(j·tan(θ/2)).
struct ContinuousImage {
  StateSpace sys;
  double Ts = 0;  ///< 0: the loop was continuous
  double to_hz(double w) const {
    return Ts == 0 ? w / (2 * std::numbers::pi) : 2 * std::atan(w) / (2 * std::numbers::pi * Ts);
  }
};

ContinuousImage continuous_image(const StateSpace& L) {
  if (!L.is_discrete()) return {L, 0.0};
  const StateSpace unit(L.A(), L.B(), L.C(), L.D(), 2.0);
  return {d2c(unit, ConversionOptions{Discretization::Tustin, 0.0}), L.Ts()};
}

// Newton's method on a smooth real function of ω > 0, slopes by central differences. The candidates come
// from eigenvalues accurate to a few ulps times a condition number, so a few steps reach full accuracy;
// a step that does not reduce |f| ends the polishing.
template <class F>
double polish(F&& f, double w) {
  double fw = f(w);
  for (int k = 0; k < 20 && fw != 0.0; ++k) {
    const double h = 1e-6 * w;
    const double slope = (f(w + h) - f(w - h)) / (2 * h);
    if (slope == 0.0 || !std::isfinite(slope)) break;
    const double step = -fw / slope, next = w + step, f_next = f(next);
    if (!(next > 0) || !(std::abs(f_next) < std::abs(fw))) break;
    w = next, fw = f_next;
    if (std::abs(step) <= 1e-15 * w) break;
  }
  return w;
}

// Sorted, with frequencies equal to 1e-9 relative merged (a double root found twice).
std::vector<double> sorted_unique(std::vector<double> w) {
  std::sort(w.begin(), w.end());
  std::vector<double> out;
  for (double x : w)
    if (out.empty() || x - out.back() > 1e-9 * x) out.push_back(x);
  return out;
}

double phase_margin_deg(cd l) {
  const double pm = 180.0 + std::arg(l) * 180.0 / std::numbers::pi;  // (0°, 360°]
  return pm > 180.0 ? pm - 360.0 : pm;
}

// |L(jω)| = 1: the Hamiltonian level set of the continuous image at level 1.
std::vector<PhaseMarginCrossing> gain_crossovers(const ContinuousImage& c, const TransferMatrixEvaluator& G) {
  auto at = [&](double w) { return G.at({0.0, w})(0, 0); };
  std::vector<double> w;
  for (double x : level_crossings(c.sys, 1.0))
    w.push_back(x > 0 ? polish([&](double y) { return std::log(std::abs(at(y))); }, x) : x);
  std::vector<PhaseMarginCrossing> out;
  for (double x : sorted_unique(w)) out.push_back({phase_margin_deg(at(x)), c.to_hz(x)});
  return out;
}

// L(jω) real: F(s) = L(s) − L(−s) vanishes on the imaginary axis exactly where Im L(jω) = 0. L(−s) is
// realized by (−A, B, −C, D), so F = (diag(A, −A), [B; B], [C C], 0), whose zeros QZ finds.
std::vector<double> real_axis_frequencies(const ContinuousImage& c, const TransferMatrixEvaluator& G) {
  const StateSpace& s = c.sys;
  const Eigen::Index n = s.num_states();
  if (n == 0) return {};
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n), B(2 * n, 1), C(1, 2 * n);
  A.topLeftCorner(n, n) = s.A();
  A.bottomRightCorner(n, n) = -s.A();
  B << s.B(), s.B();
  C << s.C(), s.C();
  auto at = [&](double w) { return G.at({0.0, w})(0, 0); };
  std::vector<double> w;
  for (cd z : transmission_zeros(StateSpace(A, B, C, Eigen::MatrixXd::Zero(1, 1))))
    if (z.imag() > 0 && std::abs(z.real()) <= kAxisTolerance * std::abs(z)) {
      const double x = polish([&](double y) { const cd l = at(y); return l.imag() / std::abs(l); }, z.imag());
      const cd l = at(x);
      if (std::abs(l.imag()) <= kRealTolerance * std::abs(l)) w.push_back(x);
    }
  return sorted_unique(w);
}

bool has_pole_at_zero(const StateSpace& s) {
  const auto p = poles(s);
  double scale = 1.0;
  for (cd z : p) scale = std::max(scale, std::abs(z));
  return std::any_of(p.begin(), p.end(), [&](cd z) { return std::abs(z) <= 1e-12 * scale; });
}

// L real and negative: at the zeros of Im L, at ω = 0 and (discrete) at Nyquist, which is ω = ∞ of the
// image, where L = D.
std::vector<GainMarginCrossing> phase_crossovers(const ContinuousImage& c, const TransferMatrixEvaluator& G) {
  std::vector<GainMarginCrossing> out;
  auto add = [&](double re, double hz) {
    if (re < 0) out.push_back({-1.0 / re, hz});
  };
  if (!has_pole_at_zero(c.sys)) add(G.at({0.0, 0.0})(0, 0).real(), 0.0);
  for (double w : real_axis_frequencies(c, G)) add(G.at({0.0, w})(0, 0).real(), c.to_hz(w));
  if (c.Ts > 0) add(c.sys.D()(0, 0), 0.5 / c.Ts);
  return out;
}

}  // namespace

AllMargins all_margins(const StateSpace& L) {
  require(L.num_inputs() == 1 && L.num_outputs() == 1, "margins", "the open loop must have one input and one output");
  const ContinuousImage c = continuous_image(L);
  if (std::abs(std::abs(c.sys.D()(0, 0)) - 1.0) <= 1e-12)
    throw NumericalFailure(L.is_discrete() ? "margins: |L(-1)| = 1 (gain crossover at Nyquist is not isolated)"
                                           : "margins: |L(inf)| = 1 (gain crossover at infinity is not isolated)");
  const TransferMatrixEvaluator G(c.sys);
  AllMargins m;
  m.gain_margins = phase_crossovers(c, G);
  m.phase_margins = gain_crossovers(c, G);
  m.closed_loop_stable = is_stable(feedback(L, StateSpace::gain(Eigen::MatrixXd::Identity(1, 1), L.Ts())));
  m.method = "gain crossovers: imaginary eigenvalues of the Hamiltonian of L at level 1; phase crossovers: "
             "imaginary-axis zeros of L(s) - L(-s); both Newton-polished";
  if (L.is_discrete()) m.method += ", on the bilinear image of the unit circle";
  return m;
}

StabilityMargins margins(const StateSpace& L) {
  const AllMargins all = all_margins(L);
  StabilityMargins m{kInf, kNaN, kInf, kNaN, all.closed_loop_stable};
  // Sorted by frequency, so a strict comparison gives ties to the lower frequency.
  double best = kInf;
  for (const auto& g : all.gain_margins)
    if (std::abs(std::log(g.gain_margin)) < best)
      best = std::abs(std::log(g.gain_margin)), m.gain_margin = g.gain_margin, m.phase_crossover_hz = g.frequency_hz;
  for (const auto& p : all.phase_margins)
    if (std::abs(p.phase_margin_deg) < std::abs(m.phase_margin_deg))
      m.phase_margin_deg = p.phase_margin_deg, m.gain_crossover_hz = p.frequency_hz;
  return m;
}

}  // namespace ambstudio::lti
