#include "mu/mu_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.hpp"
#include "lti/analysis.hpp"
#include "lti/frequency_response.hpp"
#include "mu/square_structure.hpp"

namespace ambstudio::mu {
namespace {

using Eigen::MatrixXcd;
using cd = std::complex<double>;

struct Evaluated {
  MuPoint point;
  LowerBound lower;
  std::vector<double> scalings;
};

class PointEvaluator {
 public:
  PointEvaluator(const lti::StateSpace& M, const BlockStructure& s, const MuSweepOptions& o)
      : tf_(M), s_(s), o_(o) {}

  MatrixXcd matrix(double f_hz) const { return tf_.at_frequency(f_hz); }

  Evaluated evaluate(double f_hz, const Evaluated* neighbour, bool full_lower_bound = true) const {
    const MatrixXcd Mf = matrix(f_hz);
    Evaluated e;
    e.point.frequency_hz = f_hz;
    const UpperBound ub = mu_upper_bound(Mf, s_, o_.upper, neighbour ? neighbour->scalings : std::vector<double>{});
    e.scalings = ub.scaling_parameters;
    if (full_lower_bound || !neighbour || neighbour->lower.value == 0) e.lower = mu_lower_bound(Mf, s_, o_.lower);
    // The neighbour's worst direction is often still the worst one here: continue it too.
    if (neighbour && neighbour->lower.value > 0) {
      LowerBound again = mu_lower_bound_from(Mf, s_, neighbour->lower.direction, o_.lower);
      if (again.value > e.lower.value) e.lower = again;
    }
    e.point.upper = ub.value;
    // Rounding can leave a certified lower bound a hair above the optimised upper one; the lower is exact.
    e.point.lower = std::min(e.lower.value, ub.value * (1 + 1e-9));
    e.point.upper = std::max(ub.value, e.point.lower);
    return e;
  }

 private:
  lti::TransferMatrixEvaluator tf_;
  const BlockStructure& s_;
  const MuSweepOptions& o_;
};

// The eigenvalue of M(f) Q with the largest modulus: its imaginary part changes sign where a real
// perturbation along Q makes I − M Δ singular.
cd top_eigenvalue(const MatrixXcd& Ms, const MatrixXcd& Q) { return detail::top_eigenvalue(Ms * Q); }

// Between two grid frequencies, the frequency at which Im λ_top(M(f) Q) = 0, by bisection on log f.
double real_crossing(const PointEvaluator& ev, const detail::SquareStructure& sq, const MatrixXcd& Q, double f_lo,
                     double f_hi) {
  double im_lo = top_eigenvalue(sq.pad(ev.matrix(f_lo)), Q).imag();
  for (int it = 0; it < 60; ++it) {
    const double f = f_lo > 0 ? std::sqrt(f_lo * f_hi) : 0.5 * (f_lo + f_hi);
    const double im = top_eigenvalue(sq.pad(ev.matrix(f)), Q).imag();
    if ((im > 0) == (im_lo > 0)) f_lo = f, im_lo = im;
    else f_hi = f;
  }
  return f_lo > 0 ? std::sqrt(f_lo * f_hi) : 0.5 * (f_lo + f_hi);
}

std::vector<MatrixXcd> unit_directions(const detail::SquareStructure& sq) {
  const MatrixXcd I = MatrixXcd::Identity(sq.n, sq.n);
  return {I, -I};
}

PeakVerification verify(const lti::StateSpace& M, const MatrixXcd& Delta, double f_hz) {
  PeakVerification v;
  v.frequency_hz = f_hz;
  const double w = 2 * M_PI * f_hz;
  v.boundary_point = M.is_discrete() ? std::polar(1.0, w * M.Ts()) : cd(0, w);
  const auto poles = closed_loop_poles(M, Delta);
  v.distance = std::numeric_limits<double>::infinity();
  for (const cd p : poles) {
    const double d = std::abs(p - v.boundary_point) / (1 + std::abs(v.boundary_point));
    if (d < v.distance) v.distance = d, v.nearest_pole = p;
  }
  v.verified = v.distance <= 1e-6;
  return v;
}

}  // namespace

std::vector<std::complex<double>> closed_loop_poles(const lti::StateSpace& M, const MatrixXcd& Delta) {
  require(Delta.rows() == M.num_inputs() && Delta.cols() == M.num_outputs(), "closed_loop_poles",
          "Δ must have as many rows as M has inputs and as many columns as M has outputs");
  const MatrixXcd I = MatrixXcd::Identity(M.num_outputs(), M.num_outputs());
  const Eigen::PartialPivLU<MatrixXcd> lu(I - M.D().cast<cd>() * Delta);
  if (!(std::abs(lu.determinant()) > 1e-14)) throw NumericalFailure("closed_loop_poles: I − D Δ is singular (the loop is not well posed)");
  if (M.num_states() == 0) return {};
  const MatrixXcd A = M.A().cast<cd>() + M.B().cast<cd>() * Delta * lu.solve(M.C().cast<cd>());
  Eigen::ComplexEigenSolver<MatrixXcd> eig(A, false);
  const auto& e = eig.eigenvalues();
  return {e.data(), e.data() + e.size()};
}

MuSweep mu_sweep(const lti::StateSpace& M, const BlockStructure& structure, const MuSweepOptions& o) {
  structure.require_fits(M.num_outputs(), M.num_inputs(), "mu: the system M");
  require(o.points >= 2, "mu: --grid", "expected at least 2 frequencies");
  require(std::isfinite(o.fmin_hz) && std::isfinite(o.fmax_hz) && o.fmin_hz > 0 && o.fmax_hz > o.fmin_hz, "mu: the grid",
          "expected 0 < fmin < fmax (hertz)");
  double fmax = o.fmax_hz;
  if (M.is_discrete()) {
    const double nyquist = 0.5 / M.Ts();
    require(o.fmin_hz < nyquist, "mu: --fmin", "expected below the Nyquist frequency " + std::to_string(nyquist) + " Hz of the discrete M");
    fmax = std::min(fmax, nyquist);
  }
  if (!lti::is_stable(M))
    throw NumericalFailure("mu: the nominal loop M is unstable (spectral abscissa/radius " +
                           std::to_string(lti::spectral_abscissa(M)) + "); μ is only a robustness measure for a stable nominal loop");

  const PointEvaluator ev(M, structure, o);
  std::vector<double> grid = lti::logspace_hz(o.fmin_hz, fmax, o.points);
  if (o.include_dc) grid.insert(grid.begin(), 0.0);
  std::vector<Evaluated> evaluated;
  evaluated.reserve(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    o.cancel.throw_if_cancelled();
    const bool full = o.full_lower_bound_every <= 1 || k % std::size_t(o.full_lower_bound_every) == 0;
    evaluated.push_back(ev.evaluate(grid[k], k ? &evaluated.back() : nullptr, full));
    if (o.progress && k % 50 == 0) o.progress(0.9 * double(k) / double(grid.size()), "μ at " + std::to_string(grid[k]) + " Hz");
  }

  std::vector<Evaluated> added;
  if (o.refine) {
    const detail::SquareStructure sq(structure);
    if (structure.has_real_blocks()) {
      // Real-μ spikes: wherever the top eigenvalue of M(f)Q crosses the real axis between two grid points,
      // for Q the worst directions found there and ±I.
      for (std::size_t k = 0; k + 1 < evaluated.size(); ++k) {
        o.cancel.throw_if_cancelled();
        std::vector<MatrixXcd> directions = unit_directions(sq);
        for (const auto* e : {&evaluated[k], &evaluated[k + 1]})
          if (e->lower.value > 0) directions.push_back(e->lower.direction);
        const MatrixXcd M_lo = sq.pad(ev.matrix(grid[k])), M_hi = sq.pad(ev.matrix(grid[k + 1]));
        for (const auto& Q : directions) {
          const cd a = top_eigenvalue(M_lo, Q), b = top_eigenvalue(M_hi, Q);
          if (a.imag() == 0 || b.imag() == 0 || (a.imag() > 0) == (b.imag() > 0)) continue;
          const double f = real_crossing(ev, sq, Q, grid[k], grid[k + 1]);
          Evaluated e = ev.evaluate(f, &evaluated[k], false);
          const LowerBound at = certify_direction(ev.matrix(f), structure, Q, 1e-6);
          if (at.value > e.lower.value) e.lower = at, e.point.lower = at.value, e.point.upper = std::max(e.point.upper, at.value);
          e.point.refined = true;
          const bool known = std::any_of(added.begin(), added.end(), [f](const Evaluated& x) {
            return std::abs(x.point.frequency_hz - f) <= 1e-9 * f;
          });
          if (!known && e.lower.value > std::max(evaluated[k].lower.value, evaluated[k + 1].lower.value))
            added.push_back(std::move(e));
        }
      }
    }
    // The upper bound's grid peak: the full lower bound there and at its neighbours, then a golden-section
    // search on log f between the neighbours.
    std::size_t k = 0;
    for (std::size_t i = 1; i < evaluated.size(); ++i)
      if (evaluated[i].point.upper > evaluated[k].point.upper) k = i;
    for (std::size_t i = k > 0 ? k - 1 : 0; i <= std::min(k + 1, evaluated.size() - 1); ++i) {
      Evaluated again = ev.evaluate(grid[i], i > 0 ? &evaluated[i - 1] : nullptr, true);
      if (again.point.lower > evaluated[i].point.lower) evaluated[i] = std::move(again);
    }
    if (k > 0 && k + 1 < evaluated.size() && grid[k - 1] > 0) {
      double a = std::log(grid[k - 1]), b = std::log(grid[k + 1]);
      const double r = 0.5 * (std::sqrt(5.0) - 1);
      Evaluated best = evaluated[k];
      for (int it = 0; it < 25; ++it) {
        const double x1 = b - r * (b - a), x2 = a + r * (b - a);
        Evaluated e1 = ev.evaluate(std::exp(x1), &evaluated[k], false), e2 = ev.evaluate(std::exp(x2), &evaluated[k], false);
        if (e1.point.upper >= e2.point.upper) b = x2;
        else a = x1;
        for (auto* e : {&e1, &e2})
          if (e->point.upper > best.point.upper) best = *e;
      }
      if (best.point.frequency_hz != grid[k]) {
        best.point.refined = true;
        added.push_back(std::move(best));
      }
    }
  }

  MuSweep out;
  for (auto& e : added) evaluated.push_back(std::move(e));
  out.refined_points = int(added.size());
  std::sort(evaluated.begin(), evaluated.end(),
            [](const Evaluated& a, const Evaluated& b) { return a.point.frequency_hz < b.point.frequency_hz; });
  const Evaluated* worst = nullptr;
  for (const auto& e : evaluated) {
    out.points.push_back(e.point);
    if (e.point.upper > out.peak_upper) out.peak_upper = e.point.upper, out.peak_upper_frequency_hz = e.point.frequency_hz;
    if (e.point.lower > out.peak_lower) out.peak_lower = e.point.lower, worst = &e;
  }
  out.margin = out.peak_upper > 0 ? 1 / out.peak_upper : std::numeric_limits<double>::infinity();
  out.destabilising_size = std::numeric_limits<double>::infinity();
  if (worst) {
    out.peak_lower_frequency_hz = worst->point.frequency_hz;
    out.destabilising_size = 1 / out.peak_lower;
    out.worst_perturbation = worst->lower.perturbation;
    out.verification = verify(M, worst->lower.perturbation, worst->point.frequency_hz);
    if (!out.verification.verified)
      out.warnings.push_back("the worst perturbation closed around M leaves its nearest pole " +
                             std::to_string(out.verification.distance) + " (relative) from the stability boundary at the peak");
  } else {
    out.warnings.push_back("no destabilising perturbation was found (lower bound 0 everywhere)");
  }
  out.gap_at_peak = out.peak_upper > 0 ? (out.peak_upper - out.peak_lower) / out.peak_upper : 0;
  if (out.gap_at_peak > o.gap_warning)
    out.warnings.push_back("the bounds differ by " + std::to_string(100 * out.gap_at_peak) +
                           " % at the peak: μ lies somewhere between them");
  if (o.progress) o.progress(1.0, "μ done");
  return out;
}

}  // namespace ambstudio::mu
