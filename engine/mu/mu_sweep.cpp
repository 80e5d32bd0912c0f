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

// The bounds at one frequency, in the pieces the sweep schedules separately: the upper bound (warm-started
// from a neighbour's scalings), the multi-start lower bound, and the one local search that continues a
// neighbour's worst perturbation.
class PointEvaluator {
 public:
  PointEvaluator(const lti::StateSpace& M, const BlockStructure& s, const MuSweepOptions& o)
      : tf_(M), s_(s), o_(o), sq_(s) {}

  MatrixXcd matrix(double f_hz) const { return tf_.at_frequency(f_hz); }
  const detail::SquareStructure& square() const { return sq_; }

  void upper(const MatrixXcd& Mf, const Evaluated* warm, Evaluated& e) const {
    const UpperBound ub = mu_upper_bound(Mf, s_, o_.upper, warm ? warm->scalings : std::vector<double>{});
    e.scalings = ub.scaling_parameters;
    e.point.upper = ub.value;
  }
  void multi_start(const MatrixXcd& Mf, Evaluated& e) const { multi_start(Mf, e, o_.lower.starts); }
  // starts = 0 leaves only the dithered search (with dithering on).
  void multi_start(const MatrixXcd& Mf, Evaluated& e, int starts) const {
    if (starts <= 0 && o_.lower.dither == 0) return;
    LowerBoundOptions lower = o_.lower;
    lower.starts = starts;
    if (lower.dither_starts == 0) lower.dither_starts = std::max(starts, 2);
    keep_better(e, mu_lower_bound(Mf, s_, lower));
  }
  // One local search from a neighbour's worst perturbation (and its dithered one, with dithering on).
  void continued(const MatrixXcd& Mf, const LowerBound& from, Evaluated& e) const {
    continued(Mf, from.value > 0 ? from.direction : MatrixXcd(), from.dithered_direction, e);
  }
  void continued(const MatrixXcd& Mf, const MatrixXcd& direction, const MatrixXcd& dithered_direction, Evaluated& e) const {
    if (direction.size() == 0 && dithered_direction.size() == 0) return;
    keep_better(e, mu_lower_bound_from(Mf, s_, direction, o_.lower, dithered_direction));
  }

  // The real and the dithered bound are kept apart: each candidate may improve either.
  static void keep_better(Evaluated& e, LowerBound candidate) {
    if (candidate.value > e.lower.value) {
      take_dithered(candidate, e.lower);
      e.lower = std::move(candidate);
    } else {
      take_dithered(e.lower, candidate);
    }
  }
  static void take_dithered(LowerBound& to, const LowerBound& from) {
    if (!(from.dithered_value > to.dithered_value)) return;
    to.dithered_value = from.dithered_value;
    to.dithered_perturbation = from.dithered_perturbation;
    to.dithered_direction = from.dithered_direction;
  }
  // Rounding can leave a certified lower bound a hair above the optimised upper one; the lower is exact.
  // The dithered bound is not clamped: it bounds another μ, which may exceed this upper bound.
  static void reconcile(Evaluated& e) {
    e.point.lower = std::min(e.lower.value, e.point.upper * (1 + 1e-9));
    e.point.upper = std::max(e.point.upper, e.point.lower);
    e.point.dithered_lower = e.lower.dithered_value;
  }

 private:
  lti::TransferMatrixEvaluator tf_;
  const BlockStructure& s_;
  const MuSweepOptions& o_;
  detail::SquareStructure sq_;
};

// The eigenvalue of M(f) Q with the largest modulus: its imaginary part changes sign where a real
// perturbation along Q makes I − M Δ singular.
cd top_eigenvalue(const MatrixXcd& Ms, const MatrixXcd& Q) { return detail::top_eigenvalue(Ms * Q); }

// Between two grid frequencies whose Im λ_top(M(f) Q) differ in sign, the frequency where it is 0: the
// Illinois variant of regula falsi on x = log f (on f itself from DC), which keeps the bracket as bisection
// does but converges superlinearly where Im λ_top is smooth (Dowell & Jarratt 1971); where λ_top jumps
// (two eigenvalues trading the largest modulus) it closes on the jump, which certifies nothing.
double real_crossing(const PointEvaluator& ev, const MatrixXcd& Q, double f_lo, double f_hi, double im_lo, double im_hi) {
  const bool log_axis = f_lo > 0;
  auto to_f = [&](double x) { return log_axis ? std::exp(x) : x; };
  double a = log_axis ? std::log(f_lo) : f_lo, b = log_axis ? std::log(f_hi) : f_hi;
  double fa = im_lo, fb = im_hi;
  int side = 0;  // which end was kept last: halve its value when it is kept twice (Illinois)
  for (int it = 0; it < 100 && std::abs(b - a) > 1e-15 * std::max(1.0, std::abs(a) + std::abs(b)); ++it) {
    double x = (a * fb - b * fa) / (fb - fa);
    if (!(x > std::min(a, b) && x < std::max(a, b))) x = 0.5 * (a + b);
    const double fx = top_eigenvalue(ev.square().pad(ev.matrix(to_f(x))), Q).imag();
    if (fx == 0) return to_f(x);
    if ((fx > 0) == (fa > 0)) {
      a = x, fa = fx;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = x, fb = fx;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return to_f(0.5 * (a + b));
}

// Whether f lies within 1e-9 (relative) of a point of the sorted grid.
bool on_grid(const std::vector<double>& grid, double f) {
  const auto next = std::lower_bound(grid.begin(), grid.end(), f);
  return (next != grid.end() && *next - f <= 1e-9 * f) || (next != grid.begin() && f - next[-1] <= 1e-9 * f);
}

// The damped frequencies |Im s| (hertz, sorted) of M's poles whose damping ratio −Re s/|s| is below
// zeta_max, within [fmin, fmax] and not on the grid already: such a mode's complex-μ peak can fall between
// grid points. A discrete pole z counts as s = log(z)/Ts, its continuous equivalent (principal branch: one
// on the negative real axis resonates at Nyquist).
std::vector<double> resonance_frequencies(const lti::StateSpace& M, double zeta_max, const std::vector<double>& grid,
                                          double fmin, double fmax) {
  std::vector<double> f;
  for (const cd p : lti::poles(M)) {
    const cd s = M.is_discrete() ? std::log(p) / M.Ts() : p;
    const double fs = std::abs(s.imag()) / (2 * M_PI);
    const bool light = fs > 0 && -s.real() < zeta_max * std::abs(s);
    if (light && fs >= fmin && fs <= fmax && !on_grid(grid, fs)) f.push_back(fs);
  }
  std::sort(f.begin(), f.end());
  // A conjugate pair, or a mode repeated over channels, needs one point.
  f.erase(std::unique(f.begin(), f.end(), [](double a, double b) { return b - a <= 1e-12 * b; }), f.end());
  return f;
}

std::vector<MatrixXcd> unit_directions(const detail::SquareStructure& sq) {
  const MatrixXcd I = MatrixXcd::Identity(sq.n, sq.n);
  return {I, -I};
}

// The index of the largest upper bound.
std::size_t upper_peak(const std::vector<Evaluated>& evaluated) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < evaluated.size(); ++i)
    if (evaluated[i].point.upper > evaluated[k].point.upper) k = i;
  return k;
}

// Pass 1: the upper bound at every grid point, each warm-started from the previous one's scalings. The
// optimiser has more than one basin where the scalings of the previous frequency are a trap (the chain can
// stay on a branch that a neutral start leaves, 40 % above it near 1.3 Hz on the 30-state benchmark), so every
// full_lower_bound_every-th point is also started neutrally; where that is better, the chain goes on from
// it and walks back over the points before it while it improves them.
std::vector<Evaluated> upper_bounds(const PointEvaluator& ev, const std::vector<double>& grid,
                                    const std::vector<MatrixXcd>& matrices, const MuSweepOptions& o) {
  const std::size_t stride = std::size_t(std::max(o.full_lower_bound_every, 1));
  std::vector<Evaluated> evaluated(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    o.cancel.throw_if_cancelled();
    Evaluated& e = evaluated[k];
    e.point.frequency_hz = grid[k];
    ev.upper(matrices[k], k ? &evaluated[k - 1] : nullptr, e);
    if (k == 0 || k % stride != 0) continue;
    Evaluated cold = e;
    ev.upper(matrices[k], nullptr, cold);
    if (!(cold.point.upper < e.point.upper * (1 - 1e-9))) continue;
    e = std::move(cold);
    for (std::size_t i = k; i-- > k - stride;) {
      Evaluated back = evaluated[i];
      ev.upper(matrices[i], &evaluated[i + 1], back);
      if (!(back.point.upper < evaluated[i].point.upper * (1 - 1e-9))) break;
      evaluated[i] = std::move(back);
    }
  }
  if (o.progress) o.progress(0.45, "μ upper bound done");
  return evaluated;
}

// Pass 2: the lower bounds. First the multi-start at the upper bound's grid peak and its neighbours, which
// gives a certified lower bound β_L early; then in grid order each point continues the last perturbation
// found (one local search), and every full_lower_bound_every-th point, a resonance point (it may hold a
// narrow peak) and one with nothing to continue also run the multi-start, with all its starts only where
// its upper bound exceeds β_L so far: elsewhere μ is at most β_L, the point cannot hold the peak, and
// below_peak_starts starts keep its curve. Where the upper bound is 0, μ = 0 exactly and nothing is
// searched (but for the dithered bound, with dithering on).
void lower_bounds(const PointEvaluator& ev, const std::vector<MatrixXcd>& matrices, std::vector<Evaluated>& evaluated,
                  const MuSweepOptions& o) {
  const std::size_t peak = upper_peak(evaluated), last = evaluated.size() - 1;
  double best = 0;
  std::vector<bool> searched(evaluated.size(), false);
  for (std::size_t i = peak > 0 ? peak - 1 : 0; i <= std::min(peak + 1, last); ++i) {
    ev.multi_start(matrices[i], evaluated[i]);
    searched[i] = true;
    best = std::max(best, evaluated[i].lower.value);
  }
  // The last real and the last dithered perturbation found, continued apart.
  const LowerBound* from = evaluated[peak].lower.value > 0 ? &evaluated[peak].lower : nullptr;
  const LowerBound* dithered_from = evaluated[peak].lower.dithered_value > 0 ? &evaluated[peak].lower : nullptr;
  for (std::size_t k = 0; k <= last; ++k) {
    o.cancel.throw_if_cancelled();
    Evaluated& e = evaluated[k];
    if (e.point.upper > 0 || o.lower.dither > 0) {  // the dithered μ is not 0 where the real one is
      const bool real = e.point.upper > 0;  // else only the dithered search
      ev.continued(matrices[k], from && real ? from->direction : MatrixXcd(),
                   dithered_from ? dithered_from->dithered_direction : MatrixXcd(), e);
      const bool full =
          e.point.refined || o.full_lower_bound_every <= 1 || k % std::size_t(o.full_lower_bound_every) == 0;
      const int starts = !real ? 0 : e.point.upper > best ? o.lower.starts : o.below_peak_starts;
      if (!searched[k] && (full || !from || (!dithered_from && o.lower.dither > 0))) ev.multi_start(matrices[k], e, starts);
      if (e.lower.value > 0) from = &e.lower;
      if (e.lower.dithered_value > 0) dithered_from = &e.lower;
      best = std::max(best, e.lower.value);
    }
    PointEvaluator::reconcile(e);
    if (o.progress && k % 50 == 0) o.progress(0.45 + 0.35 * double(k) / double(evaluated.size()), "μ lower bound at " + std::to_string(e.point.frequency_hz) + " Hz");
  }
}

// Real-μ spikes: wherever the top eigenvalue of M(f)Q crosses the real axis between two grid points, for Q
// the worst directions found there and ±I, the direction is certified at the crossing. A crossing is kept
// (with its upper bound and the neighbour's continued search) only where it beats both grid neighbours.
std::vector<Evaluated> real_crossings(const PointEvaluator& ev, const BlockStructure& structure,
                                      const std::vector<MatrixXcd>& matrices, const std::vector<Evaluated>& evaluated,
                                      const MuSweepOptions& o) {
  const detail::SquareStructure& sq = ev.square();
  std::vector<MatrixXcd> padded;
  padded.reserve(matrices.size());
  for (const auto& m : matrices) padded.push_back(sq.pad(m));
  std::vector<Evaluated> added;
  for (std::size_t k = 0; k + 1 < evaluated.size(); ++k) {
    o.cancel.throw_if_cancelled();
    std::vector<MatrixXcd> directions = unit_directions(sq);
    for (const auto* e : {&evaluated[k], &evaluated[k + 1]})
      if (e->lower.value > 0) directions.push_back(e->lower.direction);
    const double f_lo = evaluated[k].point.frequency_hz, f_hi = evaluated[k + 1].point.frequency_hz;
    const double neighbours = std::max(evaluated[k].lower.value, evaluated[k + 1].lower.value);
    for (const auto& Q : directions) {
      const cd a = top_eigenvalue(padded[k], Q), b = top_eigenvalue(padded[k + 1], Q);
      if (a.imag() == 0 || b.imag() == 0 || (a.imag() > 0) == (b.imag() > 0)) continue;
      const double f = real_crossing(ev, Q, f_lo, f_hi, a.imag(), b.imag());
      const MatrixXcd Mf = ev.matrix(f);
      Evaluated e;
      e.point.frequency_hz = f;
      e.point.refined = true;
      PointEvaluator::keep_better(e, certify_direction(Mf, structure, Q, 1e-6));
      const bool known = std::any_of(added.begin(), added.end(), [f](const Evaluated& x) {
        return std::abs(x.point.frequency_hz - f) <= 1e-9 * f;
      });
      if (known || !(e.lower.value > neighbours)) continue;
      if (evaluated[k].lower.value > 0) ev.continued(Mf, evaluated[k].lower, e);
      ev.upper(Mf, &evaluated[k], e);
      PointEvaluator::reconcile(e);
      added.push_back(std::move(e));
    }
  }
  return added;
}

// The upper bound's grid peak k: a golden-section search on log f between its neighbours (one new upper
// bound per step), then the lower bounds at the best point found. Returns false if the grid point stays best.
bool refine_peak(const PointEvaluator& ev, const std::vector<Evaluated>& evaluated, Evaluated& best_out) {
  const std::size_t k = upper_peak(evaluated);
  if (k == 0 || k + 1 >= evaluated.size() || evaluated[k - 1].point.frequency_hz <= 0) return false;
  const Evaluated& centre = evaluated[k];
  auto upper_at = [&](double x) {
    Evaluated e;
    e.point.frequency_hz = std::exp(x);
    ev.upper(ev.matrix(e.point.frequency_hz), &centre, e);
    return e;
  };
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  double a = std::log(evaluated[k - 1].point.frequency_hz), b = std::log(evaluated[k + 1].point.frequency_hz);
  Evaluated e1 = upper_at(b - r * (b - a)), e2 = upper_at(a + r * (b - a));
  Evaluated best = centre;
  auto keep = [&best](const Evaluated& e) {
    if (e.point.upper > best.point.upper) best = e;
  };
  keep(e1), keep(e2);
  for (int it = 0; it < 25; ++it) {
    // The golden ratio makes the surviving interior point the next step's other one.
    if (e1.point.upper >= e2.point.upper) {
      b = std::log(e2.point.frequency_hz), e2 = std::move(e1), e1 = upper_at(b - r * (b - a));
      keep(e1);
    } else {
      a = std::log(e1.point.frequency_hz), e1 = std::move(e2), e2 = upper_at(a + r * (b - a));
      keep(e2);
    }
  }
  if (best.point.frequency_hz == centre.point.frequency_hz) return false;
  const MatrixXcd Mf = ev.matrix(best.point.frequency_hz);
  best.lower = LowerBound();
  if (centre.lower.value > 0) ev.continued(Mf, centre.lower, best);
  ev.multi_start(Mf, best);
  PointEvaluator::reconcile(best);
  best.point.refined = true;
  best_out = std::move(best);
  return true;
}

PeakVerification verify(const lti::StateSpace& M, const MatrixXcd& Delta, double f_hz) {
  PeakVerification v;
  v.frequency_hz = f_hz;
  const double w = 2 * M_PI * f_hz;
  v.boundary_point = M.is_discrete() ? std::polar(1.0, w * M.Ts()) : cd(0, w);
  if (!well_posed(M, Delta)) {  // det(I − M(s)Δ) has no finite solution set: Δ destabilises at every s
    v.well_posed = false, v.verified = true, v.distance = 0, v.nearest_pole = v.boundary_point;
    return v;
  }
  const auto poles = closed_loop_poles(M, Delta);
  v.distance = std::numeric_limits<double>::infinity();
  for (const cd p : poles) {
    const double d = std::abs(p - v.boundary_point) / (1 + std::abs(v.boundary_point));
    if (d < v.distance) v.distance = d, v.nearest_pole = p;
  }
  v.verified = v.distance <= 1e-6;
  return v;
}

// The LU factors of I − DΔ, the loop's algebraic part (Δ's shape checked); regular: the loop is well posed.
Eigen::PartialPivLU<MatrixXcd> algebraic_loop(const lti::StateSpace& M, const MatrixXcd& Delta) {
  require(Delta.rows() == M.num_inputs() && Delta.cols() == M.num_outputs(), "closed_loop_poles",
          "Δ must have as many rows as M has inputs and as many columns as M has outputs");
  const MatrixXcd I = MatrixXcd::Identity(M.num_outputs(), M.num_outputs());
  return Eigen::PartialPivLU<MatrixXcd>(I - M.D().cast<cd>() * Delta);
}

bool regular(const Eigen::PartialPivLU<MatrixXcd>& lu) { return std::abs(lu.determinant()) > 1e-14; }

}  // namespace

bool well_posed(const lti::StateSpace& M, const MatrixXcd& Delta) { return regular(algebraic_loop(M, Delta)); }

std::vector<std::complex<double>> closed_loop_poles(const lti::StateSpace& M, const MatrixXcd& Delta) {
  const Eigen::PartialPivLU<MatrixXcd> lu = algebraic_loop(M, Delta);
  if (!regular(lu)) throw NumericalFailure("closed_loop_poles: I − D Δ is singular (the loop is not well posed)");
  if (M.num_states() == 0) return {};
  const MatrixXcd A = M.A().cast<cd>() + M.B().cast<cd>() * Delta * lu.solve(M.C().cast<cd>());
  Eigen::ComplexEigenSolver<MatrixXcd> eig(A, false);
  const auto& e = eig.eigenvalues();
  return {e.data(), e.data() + e.size()};
}

MuSweep mu_sweep(const lti::StateSpace& M, const BlockStructure& structure, const MuSweepOptions& o) {
  structure.require_fits(M.num_outputs(), M.num_inputs(), "mu: the system M");
  require(o.points >= 2, "mu: --grid", "expected at least 2 frequencies");
  require(o.below_peak_starts >= 0, "mu: below_peak_starts", "expected 0 or more starts");
  require(std::isfinite(o.lower.dither) && o.lower.dither >= 0 && o.lower.dither <= 1, "mu: --dither",
          "expected a relative weight 0 ≤ ε ≤ 1 of the complex part added to each real block (0: off; section 5.2.1: 0.05)");
  require(o.lower.dither == 0 || structure.has_real_blocks(), "mu: --dither",
          "the structure " + structure.text() + " has no real block to dither");
  require(std::isfinite(o.resonance_damping) && o.resonance_damping >= 0, "mu: resonance_damping",
          "expected a damping ratio ζ ≥ 0 below which a pole of M gets a frequency point (0: none)");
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
  std::vector<double> resonances;
  if (o.refine && o.resonance_damping > 0)
    resonances = resonance_frequencies(M, o.resonance_damping, grid, o.fmin_hz, fmax);
  grid.insert(grid.end(), resonances.begin(), resonances.end());
  std::sort(grid.begin(), grid.end());
  std::vector<MatrixXcd> matrices;
  matrices.reserve(grid.size());
  for (const double f : grid) matrices.push_back(ev.matrix(f));
  std::vector<Evaluated> evaluated = upper_bounds(ev, grid, matrices, o);
  for (auto& e : evaluated)
    e.point.refined = std::binary_search(resonances.begin(), resonances.end(), e.point.frequency_hz);
  lower_bounds(ev, matrices, evaluated, o);

  std::vector<Evaluated> added;
  if (o.refine) {
    if (structure.has_real_blocks()) added = real_crossings(ev, structure, matrices, evaluated, o);
    o.cancel.throw_if_cancelled();
    Evaluated peak;
    if (refine_peak(ev, evaluated, peak)) added.push_back(std::move(peak));
  }

  MuSweep out;
  for (auto& e : added) evaluated.push_back(std::move(e));
  std::sort(evaluated.begin(), evaluated.end(),
            [](const Evaluated& a, const Evaluated& b) { return a.point.frequency_hz < b.point.frequency_hz; });
  const Evaluated* worst = nullptr;
  for (const auto& e : evaluated) {
    out.points.push_back(e.point);
    out.refined_points += e.point.refined;
    if (e.point.upper > out.peak_upper) out.peak_upper = e.point.upper, out.peak_upper_frequency_hz = e.point.frequency_hz;
    if (e.point.lower > out.peak_lower) out.peak_lower = e.point.lower, worst = &e;
    if (e.point.dithered_lower > out.peak_dithered_lower)
      out.peak_dithered_lower = e.point.dithered_lower, out.peak_dithered_lower_frequency_hz = e.point.frequency_hz;
  }
  out.dither = o.lower.dither;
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
