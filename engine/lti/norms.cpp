#include "lti/norms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/errors.hpp"
#include "lti/analysis.hpp"
#include "lti/conversions.hpp"
#include "lti/frequency_response.hpp"
#include "lti/lyapunov.hpp"

namespace ambstudio::lti {
namespace {

using Eigen::MatrixXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

// An eigenvalue λ of H(γ) is a crossing candidate if |Re λ| ≤ kAxisTolerance·|λ|. Scaled by |λ| (not by
// max(1, ‖H‖)) so that the test means the same for a resonance at 1e-3 rad/s as at 1e3 rad/s. Loose on
// purpose: rounding can push a genuine, nearly double crossing off the axis by about √ε relative, and a
// spurious candidate costs only one evaluation of G before kLevelTolerance rejects it.
constexpr double kAxisTolerance = 1e-6;
// A candidate jω is confirmed if some singular value of G(jω) lies within kLevelTolerance·γ of γ
// (the definition of a crossing; it absorbs the error in ω of a crossing on a steep resonance flank).
constexpr double kLevelTolerance = 1e-5;

// Singular values (any order) as square roots of the eigenvalues of the smaller Gram matrix: several times
// cheaper than a complex SVD, and the level-set method only needs singular values comparable to σ_max
// (the lower bound), whose absolute error ε·σ_max²/σ this keeps at rounding level.
Eigen::VectorXd singular_values(const Eigen::MatrixXcd& G) {
  if (G.size() == 0) return Eigen::VectorXd::Zero(1);
  if (G.size() == 1) return Eigen::VectorXd::Constant(1, std::abs(G(0, 0)));
  const Eigen::MatrixXcd gram = G.rows() < G.cols() ? Eigen::MatrixXcd(G * G.adjoint()) : Eigen::MatrixXcd(G.adjoint() * G);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(gram, Eigen::EigenvaluesOnly);
  return es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

double sigma_max(const Eigen::MatrixXcd& G) { return singular_values(G).maxCoeff(); }

// The same system with B·β and C/β, β² = ‖C‖/‖B‖: G is unchanged, and the two off-diagonal blocks of the
// Hamiltonian (∝ B Bᵀ and Cᵀ C) get comparable norms, which the unbalanced eigenvalue solver needs.
StateSpace equalize_io_scaling(const StateSpace& s) {
  const double nb = s.B().norm(), nc = s.C().norm();
  if (nb == 0 || nc == 0) return s;
  const double beta = std::sqrt(nc / nb);
  return StateSpace(s.A(), s.B() * beta, s.C() / beta, s.D());
}

// σ_max(G(jω)) at the frequencies it is asked for, remembering the largest value seen: the lower bound of
// the level-set iteration and where it is attained.
class PeakProbe {
 public:
  explicit PeakProbe(const StateSpace& s) : G_(s), best_(sigma_max(s.D().cast<std::complex<double>>())), best_w_(kInf) {}

  double operator()(double w) {
    const double v = sigma_max(G_.at({0.0, w}));
    if (v > best_) best_ = v, best_w_ = w;
    return v;
  }
  // True if some singular value of G(jω) equals `level` to kLevelTolerance: jω is a genuine crossing.
  bool is_crossing(double w, double level) const {
    const Eigen::VectorXd sv = singular_values(G_.at({0.0, w}));
    return (sv.array() - level).abs().minCoeff() <= kLevelTolerance * level;
  }
  // Local maximization of σ_max(G(jω)) from w, in log ω: a stencil w·e^{±h} either points uphill (step,
  // widen) or brackets the maximum (go to the vertex of the interpolating parabola, narrow). A lightly
  // damped peak of relative width ζ is found in a few dozen evaluations, far cheaper than a level-set
  // iteration; the resolution h ≥ 1e-11 leaves σ_max within ~(1e-11/ζ)² of the local peak.
  void climb(double w) {
    if (!(w > 0) || !std::isfinite(w)) return;
    double fw = (*this)(w), h = 1e-2;
    for (int k = 0; k < 60 && h > 1e-11; ++k) {
      const double fl = (*this)(w * std::exp(-h)), fr = (*this)(w * std::exp(h));
      if (fl > fw || fr > fw) {
        w *= std::exp(fr >= fl ? h : -h);
        fw = std::max(fl, fr);
        h = std::min(2 * h, 1.0);
        continue;
      }
      const double curvature = fl - 2 * fw + fr;
      const double t = curvature < 0 ? 0.5 * h * (fl - fr) / curvature : 0.0;  // |t| ≤ h/2
      if (t != 0) {
        const double ft = (*this)(w * std::exp(t));
        if (ft > fw) w *= std::exp(t), fw = ft;
      }
      h = std::clamp(2 * std::abs(t), 1e-3 * h, 0.5 * h);
    }
  }
  double best() const { return best_; }
  double best_frequency() const { return best_w_; }

 private:
  TransferMatrixEvaluator G_;
  double best_, best_w_;
};

// Hamiltonian whose imaginary eigenvalues jω are exactly the frequencies where σ(G(jω)) = γ
// (Boyd, Balakrishnan & Kabamba 1989; Bruinsma & Steinbuch 1990). Needs γ > σ_max(D).
MatrixXd hamiltonian(const StateSpace& s, double g) {
  const Eigen::Index n = s.num_states(), m = s.num_inputs(), p = s.num_outputs();
  const MatrixXd &A = s.A(), &B = s.B(), &C = s.C(), &D = s.D();
  const MatrixXd R = D.transpose() * D - g * g * MatrixXd::Identity(m, m);
  const MatrixXd S = D * D.transpose() - g * g * MatrixXd::Identity(p, p);
  Eigen::LDLT<MatrixXd> Rf(R), Sf(S);
  const MatrixXd RiDtC = Rf.solve(D.transpose() * C);
  const MatrixXd RiBt = Rf.solve(B.transpose());
  MatrixXd H(2 * n, 2 * n);
  H.topLeftCorner(n, n) = A - B * RiDtC;
  H.topRightCorner(n, n) = -g * B * RiBt;
  H.bottomLeftCorner(n, n) = g * C.transpose() * Sf.solve(C);
  H.bottomRightCorner(n, n) = -A.transpose() + C.transpose() * D * RiBt;
  return H;
}

// The eigenvalues λ of the Hamiltonian H with Im λ ≥ 0 (one of each pair ±λ), by Van Loan's square-reduced
// method (Van Loan 1984): H² is skew-Hamiltonian, [N, G; Q, Nᵀ] with G, Q skew-symmetric, and a symplectic
// orthogonal similarity (Householder reflections diag(P, P) and Givens rotations in the planes (k, n + k);
// the Paige–Van Loan reduction) brings it to [W, X; 0, Wᵀ] with W n×n upper Hessenberg, whose eigenvalues
// are the squares λ² (each pair ±λ once). One n×n Schur form (no U) instead of a 2n×2n eigenvalue problem: several
// times cheaper. The price (Benner, Byers & Barth 2000): a small eigenvalue has an absolute error of about
// ε·‖H‖²/|λ| instead of ε·‖H‖, i.e. √ε·‖H‖ at worst; harmless here, since every candidate is confirmed by
// evaluating G (with the loose kLevelTolerance) and the bound is raised by probing and local maximization.
Eigen::VectorXcd hamiltonian_eigenvalues(const MatrixXd& H) {
  const Eigen::Index n = H.rows() / 2;
  MatrixXd M = H * H;
  // Exact skew-Hamiltonian structure (rounding in H and in the product breaks it slightly).
  const MatrixXd N = 0.5 * (M.topLeftCorner(n, n) + M.bottomRightCorner(n, n).transpose());
  const MatrixXd G = 0.5 * (M.topRightCorner(n, n) - M.topRightCorner(n, n).transpose());
  const MatrixXd Q = 0.5 * (M.bottomLeftCorner(n, n) - M.bottomLeftCorner(n, n).transpose());
  M << N, G, Q, N.transpose();
  Eigen::VectorXd work(2 * n);
  const auto reflect = [&](Eigen::Index k, Eigen::Index row) {  // diag(P, P), P zeroing M(row+2.., k) in its block
    const Eigen::Index m = n - k - 1;
    Eigen::VectorXd essential(m > 1 ? m - 1 : 0);
    double tau = 0, beta = 0;
    M.col(k).segment(row + k + 1, m).makeHouseholder(essential, tau, beta);
    for (Eigen::Index off : {Eigen::Index{0}, n}) {
      M.middleRows(off + k + 1, m).applyHouseholderOnTheLeft(essential, tau, work.data());
      M.middleCols(off + k + 1, m).applyHouseholderOnTheRight(essential, tau, work.data());
    }
  };
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    reflect(k, n);  // Q(k+2.., k) = 0
    const Eigen::Index i = k + 1, j = n + k + 1;
    Eigen::JacobiRotation<double> rot;
    rot.makeGivens(M(i, k), M(j, k));  // Q(k+1, k) = 0
    M.applyOnTheLeft(i, j, rot.adjoint());
    M.applyOnTheRight(i, j, rot);
    reflect(k, 0);  // N(k+2.., k) = 0
  }
  MatrixXd W = M.topLeftCorner(n, n);
  for (Eigen::Index k = 0; k + 2 < n; ++k) W.col(k).tail(n - k - 2).setZero();  // rounding residue
  // W is already Hessenberg: its real Schur form T directly, without U, and the eigenvalues off T's blocks.
  Eigen::RealSchur<MatrixXd> schur(n);
  schur.computeFromHessenberg(W, W, false);
  if (schur.info() != Eigen::Success) throw NumericalFailure("peak_gain: Hamiltonian eigenvalues did not converge");
  const MatrixXd& T = schur.matrixT();
  Eigen::VectorXcd l(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i + 1 == n || T(i + 1, i) == 0.0) {
      l(i) = T(i, i);
      continue;
    }
    // A 2×2 block [a b; c d] holds a complex pair: (a + d)/2 ± j√|((a − d)/2)² + b·c| (as EigenSolver).
    const double re = 0.5 * (T(i, i) + T(i + 1, i + 1)), p = 0.5 * (T(i, i) - T(i + 1, i + 1));
    const double im = std::sqrt(std::abs(p * p + T(i + 1, i) * T(i, i + 1)));
    l(i) = {re, im}, l(i + 1) = {re, -im};
    ++i;
  }
  l = l.cwiseSqrt();
  for (auto& x : l)
    if (x.imag() < 0) x = -x;
  return l;
}

// Sorted frequencies ω ≥ 0 where σ_i(G(jω)) = level for some i: candidates from the eigenvalues of
// H(level), each confirmed by evaluating G.
std::vector<double> confirmed_crossings(const StateSpace& s, const PeakProbe& probe, double level) {
  std::vector<double> w;
  for (auto l : hamiltonian_eigenvalues(hamiltonian(s, level)))
    if (l.imag() >= 0 && std::abs(l.real()) <= kAxisTolerance * std::abs(l) && probe.is_crossing(l.imag(), level))
      w.push_back(l.imag());
  std::sort(w.begin(), w.end());
  return w;
}

bool has_pole_on_imaginary_axis(const std::vector<std::complex<double>>& p, double* w) {
  for (auto z : p)
    if (std::abs(z.real()) <= 1e-12 * std::abs(z) || z == 0.0) {
      *w = std::abs(z.imag());
      return true;
    }
  return false;
}

// `p`: the poles of `original` (computed once by the caller, which also needs them).
PeakGain continuous_peak_gain(const StateSpace& original, const PeakGainOptions& o, const std::vector<std::complex<double>>& p) {
  PeakGain r;
  double w_axis = 0;
  if (has_pole_on_imaginary_axis(p, &w_axis)) {
    r.value = r.upper_bound = kInf;
    r.peak_frequency_hz = w_axis / (2 * std::numbers::pi);
    r.method = "pole on the imaginary axis";
    return r;
  }
  if (original.num_states() == 0) {
    r.value = r.upper_bound = sigma_max(original.D().cast<std::complex<double>>());
    r.peak_frequency_hz = kInf;
    r.method = "static gain";
    return r;
  }
  const StateSpace s = equalize_io_scaling(original);
  // Lower bound from the candidate frequencies of Bruinsma & Steinbuch: ∞ (D, in the constructor), 0 and
  // the poles' natural frequencies, then a local climb from the best of them.
  PeakProbe probe(s);
  probe(0.0);
  for (auto z : p)
    if (z.imag() >= 0) probe(std::abs(z));
  probe.climb(probe.best_frequency());
  if (probe.best() == 0.0) {
    r.method = "G vanishes at 0, at infinity and at every pole's natural frequency: taken as identically zero";
    return r;
  }
  std::string stop;
  for (r.iterations = 0; r.iterations < o.max_iterations && stop.empty();) {
    const double level = (1.0 + 2.0 * o.relative_tolerance) * probe.best();
    ++r.iterations;
    const auto w = confirmed_crossings(s, probe, level);
    // σ_max < level at 0 and ∞ (both probed), so the sign of σ_max − level is constant between
    // consecutive crossings and one probe per interval decides it.
    for (size_t i = 0; i + 1 < w.size(); ++i) probe(0.5 * (w[i] + w[i + 1]));
    if (w.empty())
      stop = "no crossing at the level";
    else if (probe.best() < level)
      stop = "no probe between crossings reached the level";
    else
      probe.climb(probe.best_frequency());
    if (!stop.empty()) r.upper_bound = level;
  }
  if (stop.empty()) throw NumericalFailure("peak_gain: level-set iteration did not converge");
  r.value = probe.best();
  r.peak_frequency_hz = probe.best_frequency() / (2 * std::numbers::pi);
  r.method = "Hamiltonian level-set iteration (Bruinsma-Steinbuch), stopped: " + stop;
  return r;
}

// peak_gain with the poles `p` of `sys` already computed.
PeakGain peak_gain_with_poles(const StateSpace& sys, const PeakGainOptions& options, const std::vector<std::complex<double>>& p) {
  require(options.relative_tolerance > 0 && options.max_iterations > 0, "PeakGainOptions", "must be positive");
  if (!sys.is_discrete()) return continuous_peak_gain(sys, options, p);
  for (auto z : p)
    if (std::abs(std::abs(z) - 1.0) <= 1e-12) {
      PeakGain r;
      r.value = r.upper_bound = kInf;
      r.peak_frequency_hz = std::abs(std::arg(z)) / (2 * std::numbers::pi * sys.Ts());
      r.method = "pole on the unit circle";
      return r;
    }
  // z = (1 + s)/(1 − s) maps the unit circle onto the imaginary axis: e^{jθ} ↔ s = j tan(θ/2).
  ConversionOptions o;
  o.method = Discretization::Tustin;
  StateSpace unit(sys.A(), sys.B(), sys.C(), sys.D(), 2.0);
  const StateSpace image = d2c(unit, o);
  PeakGain r = continuous_peak_gain(image, options, poles(image));
  const double w = 2 * std::numbers::pi * r.peak_frequency_hz;
  const double theta = std::isinf(w) ? std::numbers::pi : 2.0 * std::atan(w);
  r.peak_frequency_hz = theta / (2 * std::numbers::pi * sys.Ts());
  r.method += " on the bilinear image of the unit circle";
  return r;
}

}  // namespace

std::vector<double> level_crossings(const StateSpace& continuous_sys, double level) {
  require(!continuous_sys.is_discrete(), "level_crossings", "needs a continuous system");
  require(level > 0, "level_crossings", "level must be positive");
  const Eigen::VectorXd d = singular_values(continuous_sys.D().cast<std::complex<double>>());
  require((d.array() - level).abs().minCoeff() > 1e-12 * level, "level_crossings", "level is a singular value of D");
  if (continuous_sys.num_states() == 0) return {};
  const StateSpace s = equalize_io_scaling(continuous_sys);
  return confirmed_crossings(s, PeakProbe(s), level);
}

PeakGain peak_gain(const StateSpace& sys, const PeakGainOptions& options) { return peak_gain_with_poles(sys, options, poles(sys)); }

PeakGain hinf_norm(const StateSpace& sys, const PeakGainOptions& options) {
  const auto p = poles(sys);  // is_stable(sys), without a second eigenvalue problem
  const bool stable = std::all_of(p.begin(), p.end(), [&](std::complex<double> z) { return sys.is_discrete() ? std::abs(z) < 1.0 : z.real() < 0.0; });
  if (!stable) {
    PeakGain r;
    r.value = r.upper_bound = kInf;
    r.method = "unstable system: the H-infinity norm is infinite (use peak_gain for the L-infinity norm)";
    return r;
  }
  return peak_gain_with_poles(sys, options, p);
}

double h2_norm(const StateSpace& sys) {
  if (!is_stable(sys)) return kInf;
  const MatrixXd BBt = sys.B() * sys.B().transpose();
  if (!sys.is_discrete()) {
    if (sys.D().cwiseAbs().maxCoeff() > 0.0) return kInf;
    const MatrixXd P = solve_continuous_lyapunov(sys.A(), BBt);
    return std::sqrt(std::max(0.0, (sys.C() * P * sys.C().transpose()).trace()));
  }
  const MatrixXd P = solve_discrete_lyapunov(sys.A(), BBt);
  return std::sqrt(std::max(0.0, (sys.C() * P * sys.C().transpose() + sys.D() * sys.D().transpose()).trace()));
}

}  // namespace ambstudio::lti
