#include "mu/upper_bound.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/errors.hpp"
#include "mu/square_structure.hpp"

namespace ambstudio::mu {
namespace {

using Eigen::MatrixXcd;
using Eigen::VectorXd;
using cd = std::complex<double>;
const cd j(0.0, 1.0);

// The optimisation variables: per block, the factor L_b of D_b = L_b L_b* (e^{s} I for a full block or an
// unrepeated scalar; lower triangular with diagonal e^{s_i} for a repeated scalar, whose D_b is any
// Hermitian positive matrix), then per real block the Hermitian G̃_b (K² reals). Each variable is described
// by where it sits, so that the gradient needs no n×n derivative matrix (see Objective::gradient).
struct Parameter {
  enum Kind { BlockExp, LDiagExp, LOffRe, LOffIm, GDiag, GOffRe, GOffIm } kind;
  int p = 0, q = 0;  ///< the entry (row p, column q ≤ p) it sets; for BlockExp the block's offset and size
};

std::vector<Parameter> parameters_of(const detail::SquareStructure& s, bool use_g) {
  std::vector<Parameter> out;
  for (const auto& b : s.blocks) {
    const int o = b.offset, K = b.size;
    if (b.kind == BlockKind::FullComplex || K == 1) {
      out.push_back({Parameter::BlockExp, o, K});
    } else {
      for (int r = 0; r < K; ++r)
        for (int c = 0; c <= r; ++c) {
          if (r == c) out.push_back({Parameter::LDiagExp, o + r, o + r});
          else out.push_back({Parameter::LOffRe, o + r, o + c}), out.push_back({Parameter::LOffIm, o + r, o + c});
        }
    }
    if (!use_g || b.kind != BlockKind::RepeatedReal) continue;
    for (int r = 0; r < K; ++r)
      for (int c = 0; c <= r; ++c) {
        if (r == c) out.push_back({Parameter::GDiag, o + r, o + r});
        else out.push_back({Parameter::GOffRe, o + r, o + c}), out.push_back({Parameter::GOffIm, o + r, o + c});
      }
  }
  return out;
}

// f(x) = λ_max(H), H = N*N + j(G̃N − N*G̃), N = L* M L^{-*}, smoothed as f_τ = τ log Σ exp(λ_i/τ) (≥ λ_max,
// equal as τ → 0): λ_max is nonsmooth where it is multiple, which is typical at the optimum, and BFGS stalls
// there. The workspace is kept between calls: the optimiser evaluates it a few hundred times per frequency.
// N is the side of the square M when it is small (fixed-size matrices: no allocation, unrolled products),
// else Eigen::Dynamic.
template <int N>
class Objective {
  using Mat = Eigen::Matrix<cd, N, N>;
  using Vec = Eigen::Matrix<cd, N, 1>;

 public:
  Objective(const MatrixXcd& M, const detail::SquareStructure& s, bool use_g)
      : M_(M), params_(parameters_of(s, use_g)), n_(s.n) {
    for (auto* m : {&L_, &G_, &Linv_adj_, &T_, &N_, &H_}) m->resize(n_, n_);
  }
  int size() const { return int(params_.size()); }

  /// f_τ(x); `top` receives the unsmoothed λ_max (the value the bound is read from), `gradient` ∇f_τ.
  double operator()(const VectorXd& x, double tau, double* top, VectorXd* gradient = nullptr) {
    build(x);
    Linv_adj_.setIdentity();  // L is lower triangular with a positive diagonal: L^{-*} by triangular solve
    L_.adjoint().template triangularView<Eigen::Upper>().solveInPlace(Linv_adj_);
    T_.noalias() = M_ * Linv_adj_;
    N_.noalias() = L_.adjoint() * T_;
    H_.noalias() = N_.adjoint() * N_;
    T_.noalias() = G_ * N_;  // (G̃N)* = N*G̃ as G̃ is Hermitian
    H_ += j * (T_ - T_.adjoint());
    eig_.compute(H_, gradient ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
    const auto& lambda = eig_.eigenvalues();
    const double lmax = lambda.maxCoeff();
    if (top) *top = lmax;
    const Eigen::Matrix<double, N, 1> w = ((lambda.array() - lmax) / tau).exp().matrix();
    const double sum = w.sum();
    if (gradient) {
      gradient->setZero(size());
      for (Eigen::Index i = 0; i < lambda.size(); ++i)
        if (w(i) >= 1e-12 * sum) add_gradient(eig_.eigenvectors().col(i), w(i) / sum, *gradient);
    }
    return lmax + tau * std::log(sum);
  }

  /// L and G̃ at x (for the certificate D = LL*, G = L G̃ L*).
  void scalings(const VectorXd& x, MatrixXcd& L, MatrixXcd& G) {
    build(x);
    L = L_, G = G_;
  }

 private:
  void build(const VectorXd& x) {
    L_.setZero(), G_.setZero();
    for (int k = 0; k < size(); ++k) {
      const Parameter& a = params_[k];
      switch (a.kind) {
        case Parameter::BlockExp: L_.block(a.p, a.p, a.q, a.q).diagonal().setConstant(std::exp(x(k))); break;
        case Parameter::LDiagExp: L_(a.p, a.p) = std::exp(x(k)); break;
        case Parameter::LOffRe: L_(a.p, a.q) = cd(x(k), x(k + 1)); break;
        case Parameter::LOffIm: break;  // set with its real part
        case Parameter::GDiag: G_(a.p, a.p) = x(k); break;
        case Parameter::GOffRe: G_(a.p, a.q) = cd(x(k), x(k + 1)), G_(a.q, a.p) = cd(x(k), -x(k + 1)); break;
        case Parameter::GOffIm: break;
      }
    }
  }

  // Adds weight·v*∂H v for every variable, with u = N v, ∂N = X N − N X, X = ∂L* L^{-*}:
  //   v*∂H v = 2 Re(u*∂N v) − 2 Im(w*∂N v), w = G̃ v, for an L variable;  v*∂H v = −2 Im(v*∂G̃ u) for a G̃ one.
  // An L entry ∂L = c e_p e_qᵀ gives X y = c̄ (ℓ_p y) e_q (ℓ_p: row p of L^{-*}), so ∂N v = c̄ ((ℓ_p u) e_q −
  // (ℓ_p v) N e_q): every term is an entry of u, w, L^{-*}u, L^{-*}v, N*u or N*w. A whole block e^{s} I
  // has X = E_b (its L^{-*} is e^{−s} I), so ∂N v = E_b u − N E_b v.
  void add_gradient(const Vec& v, double weight, VectorXd& g) const {
    const Vec u = N_ * v, w = G_ * v, lu = Linv_adj_ * u, lv = Linv_adj_ * v;
    const Vec Nu = N_.adjoint() * u, Nw = N_.adjoint() * w;  // (u*N)_q = conj(Nu_q)
    auto entry = [&](int p, int q, cd c) {  // v*∂H v for ∂L = c e_p e_qᵀ
      const cd udn = std::conj(c) * (lu(p) * std::conj(u(q)) - lv(p) * std::conj(Nu(q)));
      const cd wdn = std::conj(c) * (lu(p) * std::conj(w(q)) - lv(p) * std::conj(Nw(q)));
      return 2 * udn.real() - 2 * wdn.imag();
    };
    for (int k = 0; k < size(); ++k) {
      const Parameter& a = params_[k];
      double d = 0;
      switch (a.kind) {
        case Parameter::BlockExp:
          for (int i = a.p; i < a.p + a.q; ++i) {
            const cd udn = std::conj(u(i)) * u(i) - std::conj(Nu(i)) * v(i);
            const cd wdn = std::conj(w(i)) * u(i) - std::conj(Nw(i)) * v(i);
            d += 2 * udn.real() - 2 * wdn.imag();
          }
          break;
        case Parameter::LDiagExp: d = entry(a.p, a.p, L_(a.p, a.p)); break;
        case Parameter::LOffRe: d = entry(a.p, a.q, 1.0); break;
        case Parameter::LOffIm: d = entry(a.p, a.q, j); break;
        case Parameter::GDiag: d = -2 * (std::conj(v(a.p)) * u(a.p)).imag(); break;
        case Parameter::GOffRe: d = -2 * (std::conj(v(a.p)) * u(a.q) + std::conj(v(a.q)) * u(a.p)).imag(); break;
        case Parameter::GOffIm: d = -2 * (j * (std::conj(v(a.p)) * u(a.q) - std::conj(v(a.q)) * u(a.p))).imag(); break;
      }
      g(k) += weight * d;
    }
  }

  const Mat M_;
  std::vector<Parameter> params_;
  int n_;
  Mat L_, G_, Linv_adj_, T_, N_, H_;
  Eigen::SelfAdjointEigenSolver<Mat> eig_;
};

// The best point of one BFGS run.
struct Best {
  VectorXd x;
  double value;  ///< unsmoothed λ_max at x: β² ≥ μ²
};

// BFGS with a backtracking (Armijo) line search on f_τ from x; every iterate's unsmoothed λ_max is a valid
// bound, and the best one is kept in `best`. Gradients are taken at accepted points only: the line search
// and the lengthening compare values.
template <class Objective>
void bfgs_stage(Objective& f_of, double tau, VectorXd x, Best& best, const UpperBoundOptions& options, int& iterations) {
  VectorXd g;
  double top = 0;
  double f = f_of(x, tau, &top, &g);
  Eigen::MatrixXd Hinv = Eigen::MatrixXd::Identity(f_of.size(), f_of.size());
  for (int it = 0; it < options.max_iterations; ++it, ++iterations) {
    // β = 0 is certified once λ_max ≤ 0 (a real block facing a non-real M entry, for one).
    if (best.value <= 0 || g.norm() <= 1e-14 * std::max(1.0, std::abs(f))) break;
    VectorXd p = -Hinv * g;
    if (p.dot(g) >= 0) Hinv.setIdentity(), p = -g;
    const double slope = p.dot(g);
    double t = 1.0, f_new = 0, top_new = 0;
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls, t *= 0.5) {
      f_new = f_of(x + t * p, tau, &top_new);
      if (std::isfinite(f_new) && f_new <= f + 1e-4 * t * slope) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    // A full first step may be far too short where f is nearly linear (a G scaling on its way to
    // infinity): lengthen it while the Armijo condition keeps holding.
    double t_new = t;
    for (double t2 = 2 * t; t == 1.0 && t2 <= 1e6; t2 *= 2) {
      double top2 = 0;
      const double f2 = f_of(x + t2 * p, tau, &top2);
      if (!std::isfinite(f2) || f2 > f + 1e-4 * t2 * slope || f2 >= f_new) break;
      t_new = t2, f_new = f2, top_new = top2;
    }
    const VectorXd x_new = x + t_new * p;
    VectorXd g_new;
    f_of(x_new, tau, nullptr, &g_new);
    const double decrease = f - f_new;
    const VectorXd step = x_new - x, dg = g_new - g;
    const double sy = step.dot(dg);
    if (sy > 1e-16 * step.norm() * dg.norm()) {
      const double rho = 1.0 / sy;
      const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(f_of.size(), f_of.size());
      Hinv = (I - rho * step * dg.transpose()) * Hinv * (I - rho * dg * step.transpose()) + rho * step * step.transpose();
    }
    x = x_new, f = f_new, g = g_new;
    if (top_new < best.value) best.value = top_new, best.x = x;
    if (decrease <= options.relative_tolerance * std::max(std::abs(f), 1e-300)) break;
  }
}

template <int N>
UpperBound optimised(const MatrixXcd& Ms, const detail::SquareStructure& square, const UpperBoundOptions& options,
                     const std::vector<double>& warm_start) {
  Objective<N> f_of(Ms, square, options.use_g_scalings);
  // The warm start (the previous frequency's scalings) only where it beats the neutral start: a large G
  // that zeroed a real block on one side of a crossing is far off on the other side. A warm start is near
  // the optimum of the sharp objective already, so it skips the wide smoothings (τ ≥ 1e-4 λ_max), which
  // would pull it away first: half the work of a sweep, and on the 30-state benchmark it also keeps the
  // chain from lagging on the branch of a neighbour (engine/mu/README.md).
  Best best{VectorXd::Zero(f_of.size()), 0};
  bool warm = false;
  f_of(best.x, 1.0, &best.value);
  if (int(warm_start.size()) == f_of.size()) {
    const VectorXd xw = Eigen::Map<const VectorXd>(warm_start.data(), f_of.size());
    double fw = 0;
    f_of(xw, 1.0, &fw);
    if (std::isfinite(fw) && fw < best.value) best = {xw, fw}, warm = true;
  }

  UpperBound result;
  // τ shrinks by stages relative to the current λ_max, each stage starting from the best point so far with a
  // fresh BFGS matrix; the sharpest stage runs twice, as a restart gets BFGS off the kinks of λ_max where it
  // stalled (on the SLICOT cases, from 7e-9 above AB13MD's bound to 1e-10).
  int stages = 0;
  for (const double tau_rel : {1e-2, 1e-3, 1e-4, 1e-6, 1e-9, 1e-9}) {
    if (warm && tau_rel > 1e-6) continue;
    bfgs_stage(f_of, tau_rel * std::max(std::abs(best.value), 1e-300), best.x, best, options, result.iterations);
    ++stages;
    if (best.value <= 0) break;
  }
  result.converged = result.iterations < stages * options.max_iterations;

  MatrixXcd L, G;
  f_of.scalings(best.x, L, G);
  result.value = std::sqrt(std::max(best.value, 0.0));
  result.D = L * L.adjoint();
  result.G = L * G * L.adjoint();
  result.scaling_parameters.assign(best.x.data(), best.x.data() + best.x.size());
  return result;
}

}  // namespace

UpperBound mu_upper_bound(const MatrixXcd& M, const BlockStructure& structure, const UpperBoundOptions& options,
                          const std::vector<double>& warm_start) {
  structure.require_fits(int(M.rows()), int(M.cols()), "mu_upper_bound: M");
  if (!M.allFinite()) throw InvalidInput("mu_upper_bound: M has a non-finite entry; expected finite numbers");
  const detail::SquareStructure square(structure);
  const MatrixXcd Ms = square.pad(M);
  switch (square.n) {
    case 1: return optimised<1>(Ms, square, options, warm_start);
    case 2: return optimised<2>(Ms, square, options, warm_start);
    case 3: return optimised<3>(Ms, square, options, warm_start);
    case 4: return optimised<4>(Ms, square, options, warm_start);
    default: return optimised<Eigen::Dynamic>(Ms, square, options, warm_start);
  }
}

}  // namespace ambstudio::mu
