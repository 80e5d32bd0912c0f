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
// Hermitian positive matrix), then per real block the Hermitian G̃_b (K² reals).
class Scalings {
 public:
  Scalings(const detail::SquareStructure& s, bool use_g) : s_(s) {
    for (const auto& b : s.blocks) {
      const bool repeated = b.kind != BlockKind::FullComplex && b.size > 1;
      d_count_.push_back(repeated ? b.size * b.size : 1);
      g_count_.push_back(use_g && b.kind == BlockKind::RepeatedReal ? b.size * b.size : 0);
      size_ += d_count_.back() + g_count_.back();
    }
  }
  int size() const { return size_; }

  // L and G̃ from x, and the derivative matrices ∂L/∂x_k (for the L parameters) or ∂G̃/∂x_k.
  void build(const VectorXd& x, MatrixXcd& L, MatrixXcd& G, std::vector<MatrixXcd>* dL, std::vector<MatrixXcd>* dG) const {
    const int n = s_.n;
    L = MatrixXcd::Zero(n, n);
    G = MatrixXcd::Zero(n, n);
    if (dL) dL->assign(size_, MatrixXcd());
    if (dG) dG->assign(size_, MatrixXcd());
    int k = 0;
    for (std::size_t bi = 0; bi < s_.blocks.size(); ++bi) {
      const auto& b = s_.blocks[bi];
      const int o = b.offset, K = b.size;
      if (d_count_[bi] == 1) {
        const double e = std::exp(x(k));
        L.block(o, o, K, K) = MatrixXcd::Identity(K, K) * e;
        if (dL) (*dL)[k] = unit_block(o, K, MatrixXcd::Identity(K, K) * e);
        ++k;
      } else {
        for (int r = 0; r < K; ++r)
          for (int c = 0; c <= r; ++c) {
            if (r == c) {
              const double e = std::exp(x(k));
              L(o + r, o + r) = e;
              if (dL) (*dL)[k] = entry(o + r, o + r, e);
              ++k;
            } else {
              L(o + r, o + c) = cd(x(k), x(k + 1));
              if (dL) (*dL)[k] = entry(o + r, o + c, 1.0), (*dL)[k + 1] = entry(o + r, o + c, j);
              k += 2;
            }
          }
      }
      if (g_count_[bi] == 0) continue;
      for (int r = 0; r < K; ++r)
        for (int c = 0; c <= r; ++c) {
          if (r == c) {
            G(o + r, o + r) = x(k);
            if (dG) (*dG)[k] = entry(o + r, o + r, 1.0);
            ++k;
          } else {
            G(o + r, o + c) = cd(x(k), x(k + 1));
            G(o + c, o + r) = cd(x(k), -x(k + 1));
            if (dG) {
              (*dG)[k] = entry(o + r, o + c, 1.0) + entry(o + c, o + r, 1.0);
              (*dG)[k + 1] = entry(o + r, o + c, j) + entry(o + c, o + r, -j);
            }
            k += 2;
          }
        }
    }
  }

 private:
  MatrixXcd entry(int r, int c, cd v) const {
    MatrixXcd E = MatrixXcd::Zero(s_.n, s_.n);
    E(r, c) = v;
    return E;
  }
  MatrixXcd unit_block(int o, int K, const MatrixXcd& value) const {
    MatrixXcd E = MatrixXcd::Zero(s_.n, s_.n);
    E.block(o, o, K, K) = value;
    return E;
  }

  const detail::SquareStructure& s_;
  std::vector<int> d_count_, g_count_;
  int size_ = 0;
};

// f(x) = λ_max(H), H = N*N + j(G̃N − N*G̃), N = L* M L^{-*}, smoothed as f_τ = τ log Σ exp(λ_i/τ) (≥ λ_max,
// equal as τ → 0): λ_max is nonsmooth where it is multiple, which is typical at the optimum, and BFGS stalls
// there. The gradient is Σ w_i v_i* ∂H v_i (softmax weights w_i, unit eigenvectors v_i), with u = N v,
// X = ∂L* L^{-*}, ∂N = X N − N X: v*∂H v = 2 Re(u* ∂N v) − 2 Im(v* G̃ ∂N v); for a G̃ parameter,
// v*∂H v = −2 Im(v* ∂G̃ N v). `top` receives the unsmoothed λ_max, the value the bound is read from.
double objective(const MatrixXcd& M, const Scalings& sc, const VectorXd& x, double tau, VectorXd* gradient, double* top) {
  MatrixXcd L, G;
  std::vector<MatrixXcd> dL, dG;
  sc.build(x, L, G, gradient ? &dL : nullptr, gradient ? &dG : nullptr);
  // L is block lower triangular with a positive diagonal: invert by triangular solve.
  const MatrixXcd Linv_adj = L.adjoint().triangularView<Eigen::Upper>().solve(MatrixXcd::Identity(L.rows(), L.cols()));
  const MatrixXcd N = L.adjoint() * M * Linv_adj;
  MatrixXcd H = N.adjoint() * N + j * (G * N - N.adjoint() * G);
  H = 0.5 * (H + H.adjoint()).eval();
  Eigen::SelfAdjointEigenSolver<MatrixXcd> eig(H);
  const VectorXd& lambda = eig.eigenvalues();
  const double lmax = lambda.maxCoeff();
  if (top) *top = lmax;
  const VectorXd w = ((lambda.array() - lmax) / tau).exp().matrix();
  const double sum = w.sum();
  if (gradient) {
    gradient->setZero(x.size());
    for (Eigen::Index i = 0; i < lambda.size(); ++i) {
      if (w(i) < 1e-12 * sum) continue;
      const Eigen::VectorXcd v = eig.eigenvectors().col(i), u = N * v;
      for (int k = 0; k < x.size(); ++k) {
        double d;
        if (dL[k].size()) {
          const MatrixXcd X = dL[k].adjoint() * Linv_adj;
          const Eigen::VectorXcd dNv = X * u - N * (X * v);
          d = 2 * (u.adjoint() * dNv)(0).real() - 2 * (v.adjoint() * G * dNv)(0).imag();
        } else {
          d = -2 * (v.adjoint() * dG[k] * u)(0).imag();
        }
        (*gradient)(k) += w(i) / sum * d;
      }
    }
  }
  return lmax + tau * std::log(sum);
}

}  // namespace

UpperBound mu_upper_bound(const MatrixXcd& M, const BlockStructure& structure, const UpperBoundOptions& options,
                          const std::vector<double>& warm_start) {
  structure.require_fits(int(M.rows()), int(M.cols()), "mu_upper_bound: M");
  if (!M.allFinite()) throw InvalidInput("mu_upper_bound: M has a non-finite entry; expected finite numbers");
  const detail::SquareStructure square(structure);
  const MatrixXcd Ms = square.pad(M);
  const Scalings sc(square, options.use_g_scalings);
  // The warm start (the previous frequency's scalings) only where it beats the neutral start: a large G
  // that zeroed a real block on one side of a crossing is far off on the other side.
  VectorXd x = VectorXd::Zero(sc.size());
  double best = 0;
  objective(Ms, sc, x, 1.0, nullptr, &best);
  if (int(warm_start.size()) == sc.size()) {
    const VectorXd xw = Eigen::Map<const VectorXd>(warm_start.data(), sc.size());
    double fw = 0;
    objective(Ms, sc, xw, 1.0, nullptr, &fw);
    if (std::isfinite(fw) && fw < best) x = xw, best = fw;
  }
  VectorXd best_x = x;

  UpperBound result;
  // BFGS with a backtracking (Armijo) line search on f_τ, τ shrinking by stages relative to the current
  // λ_max; every iterate's unsmoothed λ_max is a valid bound, and the best one is kept.
  for (const double tau_rel : {1e-2, 1e-3, 1e-4, 1e-6, 1e-9}) {
    const double tau = tau_rel * std::max(std::abs(best), 1e-300);
    VectorXd g;
    double top = 0;
    double f = objective(Ms, sc, x, tau, &g, &top);
    Eigen::MatrixXd Hinv = Eigen::MatrixXd::Identity(sc.size(), sc.size());
    for (int it = 0; it < options.max_iterations; ++it, ++result.iterations) {
      // β = 0 is certified once λ_max ≤ 0 (a real block facing a non-real M entry, for one).
      if (best <= 0 || g.norm() <= 1e-14 * std::max(1.0, std::abs(f))) break;
      VectorXd p = -Hinv * g;
      if (p.dot(g) >= 0) Hinv.setIdentity(), p = -g;
      double t = 1.0, f_new = 0, top_new = 0;
      VectorXd x_new, g_new;
      bool accepted = false;
      for (int ls = 0; ls < 40; ++ls, t *= 0.5) {
        x_new = x + t * p;
        f_new = objective(Ms, sc, x_new, tau, &g_new, &top_new);
        if (std::isfinite(f_new) && f_new <= f + 1e-4 * t * p.dot(g)) {
          accepted = true;
          break;
        }
      }
      if (!accepted) break;
      // A full first step may be far too short where f is nearly linear (a G scaling on its way to
      // infinity): lengthen it while the Armijo condition keeps holding.
      for (double t2 = 2 * t; t == 1.0 && t2 <= 1e6; t2 *= 2) {
        VectorXd x2 = x + t2 * p, g2;
        double top2 = 0;
        const double f2 = objective(Ms, sc, x2, tau, &g2, &top2);
        if (!std::isfinite(f2) || f2 > f + 1e-4 * t2 * p.dot(g) || f2 >= f_new) break;
        x_new = x2, f_new = f2, g_new = g2, top_new = top2;
      }
      const double decrease = f - f_new;
      const VectorXd step = x_new - x, dg = g_new - g;
      const double sy = step.dot(dg);
      if (sy > 1e-16 * step.norm() * dg.norm()) {
        const double rho = 1.0 / sy;
        const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(sc.size(), sc.size());
        Hinv = (I - rho * step * dg.transpose()) * Hinv * (I - rho * dg * step.transpose()) + rho * step * step.transpose();
      }
      x = x_new, f = f_new, g = g_new;
      if (top_new < best) best = top_new, best_x = x;
      if (decrease <= options.relative_tolerance * std::max(std::abs(f), 1e-300)) break;
    }
    x = best_x;
    if (best <= 0) break;
  }
  result.converged = result.iterations < 5 * options.max_iterations;

  MatrixXcd L, G;
  sc.build(best_x, L, G, nullptr, nullptr);
  result.value = std::sqrt(std::max(best, 0.0));
  result.D = L * L.adjoint();
  result.G = L * G * L.adjoint();
  result.scaling_parameters.assign(best_x.data(), best_x.data() + best_x.size());
  return result;
}

}  // namespace ambstudio::mu
