#include "mu/exact_margin.hpp"

#include <cmath>
#include <limits>

#include "core/errors.hpp"
#include "lti/analysis.hpp"
#include "mu/mu_sweep.hpp"

namespace ambstudio::mu {
namespace {

Eigen::MatrixXcd delta_matrix(const BlockStructure& s, const std::vector<double>& delta) {
  Eigen::MatrixXcd D = Eigen::MatrixXcd::Zero(s.delta_outputs(), s.delta_inputs());
  for (int k = 0; k < s.size(); ++k)
    for (int i = 0; i < s.blocks()[k].outputs; ++i) D(s.output_offset(k) + i, s.input_offset(k) + i) = delta[k];
  return D;
}

// Stability measure of M closed with δ: the largest Re(pole) (continuous) or |pole| − 1 (discrete);
// ≥ 0 is unstable. A loop that is not well posed (I − DΔ singular) counts as unstable.
struct Closed {
  double measure;
  std::complex<double> pole;
};

Closed closed(const lti::StateSpace& M, const BlockStructure& s, const std::vector<double>& delta) {
  Closed c{-std::numeric_limits<double>::infinity(), {}};
  try {
    for (const auto p : closed_loop_poles(M, delta_matrix(s, delta))) {
      const double m = M.is_discrete() ? std::abs(p) - 1 : p.real();
      if (m > c.measure) c = {m, p};
    }
  } catch (const NumericalFailure&) {
    c.measure = std::numeric_limits<double>::infinity();
  }
  return c;
}

}  // namespace

ExactMargin exact_real_margin(const lti::StateSpace& M, const BlockStructure& s, const ExactMarginOptions& o) {
  s.require_fits(M.num_outputs(), M.num_inputs(), "exact margin: the system M");
  require(has_exact_margin(s), "exact margin: blocks " + s.text(),
          "expected one or two real blocks (rK); use μ for larger or complex structures");
  if (!lti::is_stable(M)) throw NumericalFailure("exact margin: the nominal loop M is unstable");
  std::vector<std::vector<double>> rays;
  if (s.size() == 1) {
    rays = {{1.0}, {-1.0}};
  } else {
    // Points on the boundary of the unit square (‖u‖∞ = 1), evenly spaced along it.
    for (int k = 0; k < o.rays; ++k) {
      const double t = 8.0 * k / o.rays;  // perimeter coordinate, 0..8
      const int side = int(t / 2);
      const double r = t - 2 * side - 1;  // −1..1 along the side
      rays.push_back(side == 0 ? std::vector<double>{1, r} : side == 1 ? std::vector<double>{-r, 1}
                               : side == 2 ? std::vector<double>{-1, -r} : std::vector<double>{r, -1});
    }
  }
  ExactMargin out;
  out.rays = int(rays.size());
  auto at = [&](const std::vector<double>& u, double t) {
    std::vector<double> d(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) d[i] = t * u[i];
    return d;
  };
  for (const auto& u : rays) {
    double stable_t = 0;
    for (int k = 1; k <= o.scan_points; ++k) {
      // Denser near 0; a ray need not be followed beyond the smallest margin found on the others.
      const double t = std::min(o.max_size * std::pow(double(k) / o.scan_points, 2), out.found ? out.value : o.max_size);
      if (closed(M, s, at(u, t)).measure < 0) {
        if (out.found && t >= out.value) break;
        stable_t = t;
        continue;
      }
      double lo = stable_t, hi = t;
      while (hi - lo > o.tolerance * std::max(1.0, hi)) {
        const double mid = 0.5 * (lo + hi);
        (closed(M, s, at(u, mid)).measure < 0 ? lo : hi) = mid;
      }
      if (!out.found || hi < out.value) {
        out.found = true;
        out.value = hi;
        out.delta = at(u, hi);
        const Closed c = closed(M, s, out.delta);
        const double angle = M.is_discrete() ? std::abs(std::arg(c.pole)) / M.Ts() : std::abs(c.pole.imag());
        out.crossing_frequency_hz = std::isfinite(c.measure) ? angle / (2 * M_PI) : 0;
      }
      break;
    }
  }
  return out;
}

}  // namespace ambstudio::mu
