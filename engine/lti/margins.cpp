#include "lti/margins.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "core/errors.hpp"
#include "lti/analysis.hpp"
#include "lti/frequency_response.hpp"
#include "lti/interconnect.hpp"

namespace ambstudio::lti {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Refines a sign change of g between a and b by bisection (in log frequency when both are positive).
template <class F>
double bisect(F&& g, double a, double b) {
  double ga = g(a);
  for (int i = 0; i < 100; ++i) {
    const double m = a > 0 ? std::sqrt(a * b) : 0.5 * (a + b);
    const double gm = g(m);
    if ((gm < 0) == (ga < 0))
      a = m, ga = gm;
    else
      b = m;
  }
  return 0.5 * (a + b);
}

}  // namespace

StabilityMargins margins(const StateSpace& L, const MarginOptions& o) {
  require(L.num_inputs() == 1 && L.num_outputs() == 1, "margins", "the open loop must have one input and one output");
  require(o.grid_points >= 10, "margins", "grid_points must be at least 10");
  StabilityMargins m;
  m.gain_margin = m.phase_margin_deg = kInf;
  m.closed_loop_stable = is_stable(feedback(L, StateSpace::gain(Eigen::MatrixXd::Identity(1, 1), L.Ts())));
  const TransferMatrixEvaluator G(L);
  auto at = [&](double f) { return G.at_frequency(f)(0, 0); };

  double fmin = 1e-4, fmax = 1e4;
  for (auto p : poles(L)) {
    const double w = L.is_discrete() ? std::abs(std::log(p)) / L.Ts() : std::abs(p);
    if (w > 1e-9 && std::isfinite(w)) fmin = std::min(fmin, w / 2 / std::numbers::pi / 100), fmax = std::max(fmax, w / 2 / std::numbers::pi * 100);
  }
  if (L.is_discrete()) fmax = 0.5 / L.Ts();
  const auto f = logspace_hz(fmin, fmax, o.grid_points);
  auto imag_part = [&](double x) { return at(x).imag(); };
  auto gain_minus_one = [&](double x) { return std::abs(at(x)) - 1.0; };
  for (size_t k = 0; k + 1 < f.size(); ++k) {
    const auto a = at(f[k]), b = at(f[k + 1]);
    if ((a.imag() < 0) != (b.imag() < 0) || b.imag() == 0) {
      const double fc = b.imag() == 0 ? f[k + 1] : bisect(imag_part, f[k], f[k + 1]);
      const auto v = at(fc);
      if (v.real() < 0 && -1.0 / v.real() < m.gain_margin) m.gain_margin = -1.0 / v.real(), m.phase_crossover_hz = fc;
    }
    if ((std::abs(a) < 1) != (std::abs(b) < 1)) {
      const double fc = bisect(gain_minus_one, f[k], f[k + 1]);
      double pm = 180.0 + std::arg(at(fc)) * 180.0 / std::numbers::pi;
      if (pm > 180) pm -= 360;
      if (std::abs(pm) < std::abs(m.phase_margin_deg)) m.phase_margin_deg = pm, m.gain_crossover_hz = fc;
    }
  }
  return m;
}

}  // namespace ambstudio::lti
