#include "mu/lower_bound.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "mu/square_structure.hpp"

namespace ambstudio::mu {
namespace {

using Eigen::MatrixXcd;
using Eigen::VectorXcd;
using cd = std::complex<double>;

MatrixXcd starting_direction(const detail::SquareStructure& s, int start, std::mt19937_64& rng) {
  MatrixXcd Q = MatrixXcd::Zero(s.n, s.n);
  std::normal_distribution<double> normal;
  for (const auto& b : s.blocks) {
    auto block = Q.block(b.offset, b.offset, b.size, b.size);
    if (start < 2) {
      block.setIdentity();
      if (start == 1) block *= -1.0;
    } else if (b.kind == BlockKind::RepeatedReal) {
      block.setIdentity();
      block *= std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    } else if (b.kind == BlockKind::RepeatedComplex) {
      block.setIdentity();
      block *= std::polar(1.0, std::uniform_real_distribution<double>(-M_PI, M_PI)(rng));
    } else {
      MatrixXcd R(b.size, b.size);
      for (int r = 0; r < b.size; ++r)
        for (int c = 0; c < b.size; ++c) R(r, c) = cd(normal(rng), normal(rng));
      block = Eigen::HouseholderQR<MatrixXcd>(R).householderQ();  // a random unitary block
    }
  }
  return Q;
}

// What every search at one M shares: the square structure, M padded to it, and which eigenvalues of M Q
// are admissible (real ones, up to the tolerance, when there are real blocks).
struct Problem {
  Problem(const MatrixXcd& M_, const BlockStructure& structure_, double real_tolerance_)
      : M(M_), structure(structure_), s(structure_), Ms(s.pad(M_)), has_real(structure_.has_real_blocks()),
        real_tolerance(real_tolerance_) {}

  /// ‖Q‖ in μ's sense (the largest σ̄ of its blocks); a 1×1 block's σ̄ is its modulus.
  double block_norm(const MatrixXcd& Q) const {
    double largest = 0;
    for (const auto& b : s.blocks)
      largest = std::max(largest, b.size == 1 ? std::abs(Q(b.offset, b.offset))
                                              : Eigen::JacobiSVD<MatrixXcd>(Q.block(b.offset, b.offset, b.size, b.size)).singularValues()(0));
    return largest;
  }

  /// A perturbation of Δ's shape (delta_outputs × delta_inputs) on the square structure (unpad's inverse).
  MatrixXcd square_of(const MatrixXcd& Delta) const {
    MatrixXcd S = MatrixXcd::Zero(s.n, s.n);
    for (int r = 0; r < s.n; ++r)
      for (int c = 0; c < s.n; ++c)
        if (s.w_of[r] >= 0 && s.z_of[c] >= 0) S(r, c) = Delta(s.w_of[r], s.z_of[c]);
    return S;
  }

  const MatrixXcd& M;
  const BlockStructure& structure;
  detail::SquareStructure s;
  MatrixXcd Ms;
  bool has_real;
  double real_tolerance;
};

// Q is kept in `best` if it certifies more than `best` does: for λ the admissible eigenvalue of M Q of
// largest modulus, Δ = Q/λ singularises I − M Δ with ‖Δ‖ = ‖Q‖/|λ|, so |λ|/‖Q‖ is a lower bound. Without
// real blocks λ's phase goes into Δ; with them λ is real up to the tolerance and its real part is used.
// `eigenvalues` are those of M Q (the caller has them from its own step).
void offer(const Problem& p, const MatrixXcd& Q, const VectorXcd& eigenvalues, LowerBound& best) {
  const double q_norm = p.block_norm(Q);
  if (!(q_norm > 0)) return;
  cd top(0, 0);
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
    const cd l = eigenvalues(i);
    if (p.has_real && std::abs(l.imag()) > p.real_tolerance * std::abs(l)) continue;
    if (std::abs(l) > std::abs(top)) top = l;
  }
  if (std::abs(top) == 0) return;
  const cd lambda = p.has_real ? cd(top.real(), 0) : top;
  const double value = std::abs(lambda) / q_norm;
  if (!(value > best.value)) return;
  const MatrixXcd square_delta = Q / lambda;
  best.value = value;
  best.direction = Q;
  best.perturbation = p.s.unpad(square_delta / (p.block_norm(square_delta) * value));
}

void offer(const Problem& p, const MatrixXcd& Q, LowerBound& best) {
  const Eigen::ComplexEigenSolver<MatrixXcd> eig(p.Ms * Q, false);
  offer(p, Q, eig.eigenvalues(), best);
}

// The certificate's check, once for the bound returned: σ_min(I − M Δ), 0 in exact arithmetic.
LowerBound finished(const Problem& p, LowerBound b) {
  if (b.value > 0) {
    const MatrixXcd I_minus = MatrixXcd::Identity(p.M.rows(), p.M.rows()) - p.M * b.perturbation;
    b.singularity_residual = Eigen::JacobiSVD<MatrixXcd>(I_minus).singularValues().tail(1)(0);
  }
  return b;
}

// The eigenvalue of M Q the ascent pursues (the largest in modulus when every block is complex, which a
// common phase rotation can make real; otherwise the one with the largest real part), with its right and
// left eigenvectors.
struct Eigenpair {
  cd value;
  VectorXcd right, left;
};

Eigenpair target_eigenpair(const Eigen::ComplexEigenSolver<MatrixXcd>& eig, bool has_real) {
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < eig.eigenvalues().size(); ++i) {
    const cd a = eig.eigenvalues()(i), b = eig.eigenvalues()(best);
    if (has_real ? a.real() > b.real() : std::abs(a) > std::abs(b)) best = i;
  }
  const MatrixXcd& V = eig.eigenvectors();
  Eigenpair p{eig.eigenvalues()(best), V.col(best), VectorXcd()};
  p.left = detail::left_eigenvector(V, best);
  return p;
}

// Each block set to the maximiser of Re(c·∂λ) over its unit set, where ∂λ = r* ∂Q x (first-order
// eigenvalue perturbation with r* = y* M / (y* x)): full blocks rank one, complex scalars a phase, real scalars ±1.
MatrixXcd ascent_step(const detail::SquareStructure& s, const MatrixXcd& M, const Eigenpair& p, cd c) {
  const cd yx = p.left.dot(p.right);  // y* x
  const VectorXcd r = (M.adjoint() * p.left) / std::conj(yx);
  MatrixXcd Q = MatrixXcd::Zero(s.n, s.n);
  for (const auto& b : s.blocks) {
    const VectorXcd rb = r.segment(b.offset, b.size), xb = p.right.segment(b.offset, b.size);
    auto block = Q.block(b.offset, b.offset, b.size, b.size);
    const cd inner = c * rb.dot(xb);  // c · r_b* x_b
    switch (b.kind) {
      case BlockKind::FullComplex: {
        const double scale = rb.norm() * xb.norm();
        if (scale > 0) block = (std::conj(c) * rb) * xb.adjoint() / scale;
        else block.setIdentity();
        break;
      }
      case BlockKind::RepeatedComplex:
        block = MatrixXcd::Identity(b.size, b.size) * (std::abs(inner) > 0 ? std::conj(inner) / std::abs(inner) : 1.0);
        break;
      case BlockKind::RepeatedReal:
        block = MatrixXcd::Identity(b.size, b.size) * (inner.real() >= 0 ? 1.0 : -1.0);
        break;
    }
  }
  return Q;
}

// Q with every complex block turned by e^{jθ} (real blocks kept).
MatrixXcd rotate_complex_blocks(const detail::SquareStructure& s, const MatrixXcd& Q, double theta) {
  MatrixXcd R = Q;
  for (const auto& b : s.blocks)
    if (b.kind != BlockKind::RepeatedReal) R.block(b.offset, b.offset, b.size, b.size) *= std::polar(1.0, theta);
  return R;
}

// Mixed structures: the common phase θ of the complex blocks at which the top eigenvalue of M Q(θ) turns
// real (a sign change of its imaginary part over a 48-point circle, then bisection), certified there.
void phase_search(const Problem& p, const MatrixXcd& Q, LowerBound& best) {
  const int samples = 48;
  auto im = [&](double theta) { return detail::top_eigenvalue(p.Ms * rotate_complex_blocks(p.s, Q, theta)).imag(); };
  double prev = im(0);
  for (int k = 1; k <= samples; ++k) {
    double lo = 2 * M_PI * (k - 1) / samples, hi = 2 * M_PI * k / samples;
    const double cur = im(hi);
    if ((prev > 0) != (cur > 0)) {
      double im_lo = prev;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi), v = im(mid);
        if ((v > 0) == (im_lo > 0)) lo = mid, im_lo = v;
        else hi = mid;
      }
      offer(p, rotate_complex_blocks(p.s, Q, 0.5 * (lo + hi)), best);
    }
    prev = cur;
  }
}

// Newton's method on the equation λ(d) = 1 for an eigenvalue λ of M Δ(d), Δ = diag(d_b U_b) with
// U_b = I for scalar blocks and the start's unit block for full ones, d_b real for real blocks and complex
// otherwise: the minimum-norm step through the two real equations Re, Im (∂λ/∂d_b = y* M E_b U_b x / y* x,
// times j for an imaginary part); then shrinking max |d_b| while re-projecting. Any point on that set
// certifies 1/max |d_b|. This is what finds real (and mixed) μ, where no eigenvalue of M Q is real at the
// vertices the power iteration visits. The solver and matrices are kept across the few hundred Newton
// steps of one search.
// N: the side of the square M when small (fixed-size matrices: no allocation in the eigenvalue problems),
// else Eigen::Dynamic.
template <int N>
class SingularSetSearch {
  using Mat = Eigen::Matrix<cd, N, N>;
  using Vec = Eigen::Matrix<cd, N, 1>;

 public:
  SingularSetSearch(const Problem& p, const MatrixXcd& Q) : p_(p), Ms_(p.Ms), k_(int(p.s.blocks.size())), d_(k_) {
    for (int i = 0; i < k_; ++i) {
      const auto& b = p.s.blocks[i];
      const MatrixXcd q = Q.block(b.offset, b.offset, b.size, b.size);
      const bool full = b.kind == BlockKind::FullComplex;
      shape_.push_back(full ? q : MatrixXcd::Identity(b.size, b.size));
      d_(i) = full ? cd(1, 0) : (b.kind == BlockKind::RepeatedReal ? cd(q(0, 0).real(), 0) : q(0, 0));
      column_.push_back(columns_);  // first Jacobian column of each block (real: one, complex: two)
      columns_ += b.kind == BlockKind::RepeatedReal ? 1 : 2;
    }
    J_.resize(2, columns_);
    delta_.setZero(p.s.n, p.s.n);
  }

  void run(int shrink_steps, LowerBound& best) {
    // Scaled so that the top eigenvalue has modulus 1: Newton starts near the set.
    const double top = std::abs(detail::top_eigenvalue(p_.Ms * MatrixXcd(delta_of(d_))));
    if (!(top > 0)) return;
    d_ /= top;
    if (!project(d_)) return;
    certify(d_, best);
    double shrink = 0.9;
    for (int step = 0; step < shrink_steps && shrink < 0.9999; ++step) {
      VectorXcd trial = d_;
      const double norm = trial.cwiseAbs().maxCoeff();
      for (int i = 0; i < k_; ++i)  // clip the largest entries to shrink·norm
        if (std::abs(trial(i)) > shrink * norm) trial(i) *= shrink * norm / std::abs(trial(i));
      if (project(trial) && trial.cwiseAbs().maxCoeff() < norm) {
        d_ = trial;
        certify(d_, best);
      } else {
        shrink = 1 - 0.5 * (1 - shrink);  // a gentler clip
      }
    }
  }

 private:
  const Mat& delta_of(const VectorXcd& v) {
    for (int i = 0; i < k_; ++i) {
      const auto& b = p_.s.blocks[i];
      delta_.block(b.offset, b.offset, b.size, b.size) = v(i) * shape_[i];
    }
    return delta_;
  }

  // Moves v onto the singular set; false if Newton does not converge. On success eig_ holds the
  // eigenvalues of M Δ(v), one of them 1.
  bool project(VectorXcd& v) {
    for (int it = 0; it < 40; ++it) {
      eig_.compute(Ms_ * delta_of(v));
      const auto& lambda = eig_.eigenvalues();
      Eigen::Index near = 0;
      for (Eigen::Index i = 1; i < lambda.size(); ++i)
        if (std::abs(lambda(i) - 1.0) < std::abs(lambda(near) - 1.0)) near = i;
      const cd residual = 1.0 - lambda(near);
      if (std::abs(residual) < 1e-13) return true;
      const Mat& V = eig_.eigenvectors();
      const Vec x = V.col(near), y = left_eigenvector(V, near);
      const cd yx = y.dot(x);
      for (int i = 0; i < k_; ++i) {
        const auto& b = p_.s.blocks[i];
        const cd c = y.dot(Ms_.middleCols(b.offset, b.size) * (shape_[i] * x.segment(b.offset, b.size))) / yx;
        J_(0, column_[i]) = c.real(), J_(1, column_[i]) = c.imag();
        if (b.kind != BlockKind::RepeatedReal) J_(0, column_[i] + 1) = -c.imag(), J_(1, column_[i] + 1) = c.real();  // j·c
      }
      Eigen::VectorXd step = minimum_norm_step(Eigen::Vector2d(residual.real(), residual.imag()));
      if (!step.allFinite()) return false;
      const double cap = 0.5 * std::max(1.0, v.norm());
      if (step.norm() > cap) step *= cap / step.norm();
      for (int i = 0; i < k_; ++i)
        v(i) += p_.s.blocks[i].kind == BlockKind::RepeatedReal ? cd(step(column_[i]), 0) : cd(step(column_[i]), step(column_[i] + 1));
    }
    return false;
  }

  // The minimum-norm solution of J s = r: Jᵀ (J Jᵀ)⁻¹ r while J has full row rank (a 2×2 solve), else the
  // SVD's least-squares one.
  Eigen::VectorXd minimum_norm_step(const Eigen::Vector2d& r) const {
    const Eigen::Matrix2d JJt = J_ * J_.transpose();
    const double det = JJt.determinant(), scale = JJt.trace();
    if (det > 1e-10 * scale * scale) return J_.transpose() * JJt.inverse() * r;
    return J_.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(r);
  }

  // A point on the set certifies 1/max|d_b|: Q = Δ(d)/max|d_b|, whose M Q has eig_'s eigenvalues scaled.
  void certify(const VectorXcd& on_set, LowerBound& best) {
    const double norm = on_set.cwiseAbs().maxCoeff();
    if (!(norm > 0)) return;
    const VectorXcd eigenvalues = eig_.eigenvalues() / norm;
    offer(p_, MatrixXcd(delta_of(on_set) / norm), eigenvalues, best);
  }

  // Row k of V⁻¹ (y* A = λ_k y*), as detail::left_eigenvector does.
  Vec left_eigenvector(const Mat& V, Eigen::Index k) {
    Vec e = Vec::Zero(V.rows());
    e(k) = 1.0;
    lu_.compute(V.transpose());
    return lu_.solve(e).conjugate();
  }

  const Problem& p_;
  const Mat Ms_;
  int k_, columns_ = 0;
  std::vector<MatrixXcd> shape_;
  std::vector<int> column_;
  VectorXcd d_;
  Eigen::MatrixXd J_;
  Mat delta_;
  Eigen::ComplexEigenSolver<Mat> eig_;
  Eigen::PartialPivLU<Mat> lu_;
};

// The search above from Q with its matrices sized at compile time for the small squares.
void singular_set_search(const Problem& p, const MatrixXcd& Q, int shrink_steps, LowerBound& best) {
  switch (p.s.n) {
    case 1: SingularSetSearch<1>(p, Q).run(shrink_steps, best); break;
    case 2: SingularSetSearch<2>(p, Q).run(shrink_steps, best); break;
    case 3: SingularSetSearch<3>(p, Q).run(shrink_steps, best); break;
    case 4: SingularSetSearch<4>(p, Q).run(shrink_steps, best); break;
    default: SingularSetSearch<Eigen::Dynamic>(p, Q).run(shrink_steps, best);
  }
}

// The power iteration of Packard & Doyle for the complex blocks (real ones take the sign of the
// alignment): with M b = β a and M* z = β w, its fixed points satisfy b = Q a and z = Q* w for the
// structured Q of unit norm built from (a, w) — full blocks Q_i = w_i a_i* / (|w_i| |a_i|), scalars
// Q_i = q I with q the phase of a_i* w_i — so that β is an eigenvalue of Q M. Returns the last Q.
MatrixXcd power_iteration(const detail::SquareStructure& s, const MatrixXcd& M, VectorXcd b, int iterations) {
  MatrixXcd Q = MatrixXcd::Identity(s.n, s.n);
  VectorXcd w = b;
  for (int it = 0; it < iterations; ++it) {
    VectorXcd a = M * b;
    if (!(a.norm() > 0)) break;
    a.normalize();
    VectorXcd z(s.n);
    for (const auto& blk : s.blocks) {
      const auto ai = a.segment(blk.offset, blk.size), wi = w.segment(blk.offset, blk.size);
      auto qi = Q.block(blk.offset, blk.offset, blk.size, blk.size);
      if (blk.kind == BlockKind::FullComplex) {
        const double na = ai.norm(), nw = wi.norm();
        if (na > 0 && nw > 0) qi = wi * ai.adjoint() / (na * nw);
      } else {
        const cd inner = ai.dot(wi);  // a_i* w_i
        cd q = std::abs(inner) > 0 ? inner / std::abs(inner) : 1.0;
        if (blk.kind == BlockKind::RepeatedReal) q = q.real() >= 0 ? 1.0 : -1.0;
        qi = MatrixXcd::Identity(blk.size, blk.size) * q;
      }
      z.segment(blk.offset, blk.size) = qi.adjoint() * wi;
    }
    w = M.adjoint() * z;
    if (!(w.norm() > 0)) break;
    w.normalize();
    b = Q * a;
    // Q a = b for the next a: rebuild b from the new w through the same alignment.
    for (const auto& blk : s.blocks) {
      const auto ai = a.segment(blk.offset, blk.size), wi = w.segment(blk.offset, blk.size);
      if (blk.kind == BlockKind::FullComplex && wi.norm() > 0) b.segment(blk.offset, blk.size) = (ai.norm() / wi.norm()) * wi;
    }
  }
  return Q;
}

}  // namespace

DitheredProblem dithered_problem(const MatrixXcd& M, const BlockStructure& structure, double epsilon) {
  require(std::isfinite(epsilon) && epsilon > 0 && epsilon <= 1, "dither",
          "expected a relative weight 0 < ε ≤ 1 of the complex part added to each real block (section 5.2.1: 0.05)");
  require(structure.has_real_blocks(), "dither", "the structure " + structure.text() + " has no real block to dither");
  structure.require_fits(int(M.rows()), int(M.cols()), "dithered_problem: M");
  std::vector<UncertaintyBlock> blocks = structure.blocks();
  int extra = 0;
  for (const auto& b : structure.blocks())
    if (b.is_real()) blocks.push_back({BlockKind::RepeatedComplex, b.outputs, b.inputs}), extra += b.outputs;
  const int z = structure.delta_inputs(), w = structure.delta_outputs();
  DitheredProblem d;
  d.structure = BlockStructure(blocks);
  d.U = Eigen::MatrixXd::Zero(z + extra, z);
  d.U.topRows(z).setIdentity();
  d.V = Eigen::MatrixXd::Zero(w, w + extra);
  d.V.leftCols(w).setIdentity();
  // The k-th added block γ_k I sees ε times the inputs of real block k and adds to its outputs: w_k =
  // (δ_k + ε γ_k) z_k.
  int added = 0;
  for (int k = 0; k < structure.size(); ++k) {
    const auto& b = structure.blocks()[k];
    if (!b.is_real()) continue;
    for (int i = 0; i < b.outputs; ++i) {
      d.U(z + added + i, structure.input_offset(k) + i) = epsilon;
      d.V(structure.output_offset(k) + i, w + added + i) = 1;
    }
    added += b.outputs;
  }
  d.M = d.U * M * d.V;
  return d;
}

namespace {

// Section 5.2.1: the search on the dithered structure, whose complex blocks beside the real ones give the
// power iteration and the phase search something to converge on; a multi-start, or one local search from
// `from` (a dithered direction) when given. Its bound is kept apart, in best.dithered_*: it bounds the
// dithered μ. Its perturbation, every real block's δ + εγ replaced by its real part, seeds the real search,
// whose result is certified for the real structure like any other candidate.
void dithered_search(const Problem& p, const LowerBoundOptions& options, const MatrixXcd& from, int shrink_steps,
                     LowerBound& best) {
  const DitheredProblem d = dithered_problem(p.M, p.structure, options.dither);
  LowerBoundOptions plain = options;
  plain.dither = 0;
  if (options.dither_starts > 0) plain.starts = options.dither_starts;
  const int n = detail::SquareStructure(d.structure).n;
  const bool continued = from.rows() == n && from.cols() == n;
  const LowerBound found = continued ? mu_lower_bound_from(d.M, d.structure, from, plain) : mu_lower_bound(d.M, d.structure, plain);
  if (!(found.value > 0)) return;
  if (found.value > best.dithered_value) {
    best.dithered_value = found.value;
    best.dithered_perturbation = d.fold(found.perturbation);
    best.dithered_direction = found.direction;
  }
  if (shrink_steps == 0) return;
  MatrixXcd seed = p.square_of(d.fold(found.perturbation));
  for (const auto& b : p.s.blocks)
    if (b.kind == BlockKind::RepeatedReal) {
      auto block = seed.block(b.offset, b.offset, b.size, b.size);
      block = block.real().cast<cd>().eval();
    }
  singular_set_search(p, seed, shrink_steps, best);
}

// A real Δ is a dithered one with γ = 0: the dithered bound is at least the real one.
void dithered_at_least_real(const Problem& p, LowerBound& best) {
  if (!(best.value > best.dithered_value)) return;
  int n_aug = p.s.n;  // the dithered square: the blocks as they are, then one per real block
  for (const auto& b : p.s.blocks)
    if (b.kind == BlockKind::RepeatedReal) n_aug += b.size;
  const int n = p.s.n;
  best.dithered_value = best.value;
  best.dithered_perturbation = best.perturbation;
  best.dithered_direction = MatrixXcd::Zero(n_aug, n_aug);
  best.dithered_direction.topLeftCorner(n, n) = best.direction;
}

void require_dither(double dither, const BlockStructure& structure, const std::string& where) {
  require(std::isfinite(dither) && dither >= 0 && dither <= 1, where + ": dither",
          "expected a relative weight 0 ≤ ε ≤ 1 of the complex part added to each real block (0: off; section 5.2.1: 0.05)");
  require(dither == 0 || structure.has_real_blocks(), where + ": dither",
          "the structure " + structure.text() + " has no real block to dither");
}

}  // namespace

LowerBound certify_direction(const MatrixXcd& M, const BlockStructure& structure, const MatrixXcd& Q,
                             double real_tolerance) {
  const Problem p(M, structure, real_tolerance);
  LowerBound out;
  out.direction = Q;
  offer(p, Q, out);
  return finished(p, out);
}

namespace {

// One start of the multi-start search: the ascent from Q, then the power iteration (complex blocks), the
// phase search (mixed structures) and the singular-set projection (real blocks) from where it ended.
void one_start(const Problem& p, MatrixXcd Q, int start, const LowerBoundOptions& options, std::mt19937_64& rng,
               LowerBound& best) {
  const detail::SquareStructure& s = p.s;
  Eigen::ComplexEigenSolver<MatrixXcd> eig;
  for (int it = 0; it < options.iterations; ++it) {
    eig.compute(p.Ms * Q);
    offer(p, Q, eig.eigenvalues(), best);
    const Eigenpair e = target_eigenpair(eig, p.has_real);
    if (std::abs(e.value) == 0 || !e.left.allFinite() || !e.right.allFinite()) break;
    // Pursue λ's growth along its own phase when a rotation can make it real, else along +Re.
    const cd c = p.has_real ? cd(1, 0) : std::conj(e.value) / std::abs(e.value);
    const MatrixXcd next = ascent_step(s, p.Ms, e, c);
    if ((next - Q).norm() <= 1e-13 * s.n) break;
    Q = next;
  }
  if (!p.structure.all_real()) {
    VectorXcd b(s.n);
    for (int i = 0; i < s.n; ++i) b(i) = cd(std::normal_distribution<double>()(rng), std::normal_distribution<double>()(rng));
    const MatrixXcd Qp = power_iteration(s, p.Ms, b.normalized(), 5 * options.iterations);
    if (p.has_real) phase_search(p, Qp, best);
    else offer(p, Qp, best);
  }
  if (p.has_real && !p.structure.all_real()) phase_search(p, Q, best);
  if (p.has_real) {
    // From the ascent's end point (a vertex for the real blocks) and, for the later starts, a random
    // point of the box for them.
    MatrixXcd from = Q;
    for (const auto& b : s.blocks)
      if (start >= 2 && b.kind == BlockKind::RepeatedReal)
        from.block(b.offset, b.offset, b.size, b.size) =
            MatrixXcd::Identity(b.size, b.size) * std::uniform_real_distribution<double>(-1, 1)(rng);
    singular_set_search(p, from, 300, best);
  }
}

}  // namespace

LowerBound mu_lower_bound(const MatrixXcd& M, const BlockStructure& structure, const LowerBoundOptions& options) {
  structure.require_fits(int(M.rows()), int(M.cols()), "mu_lower_bound: M");
  if (!M.allFinite()) throw InvalidInput("mu_lower_bound: M has a non-finite entry; expected finite numbers");
  require_dither(options.dither, structure, "mu_lower_bound");
  const Problem p(M, structure, options.real_tolerance);
  std::mt19937_64 rng(options.seed);
  LowerBound best;
  best.direction = starting_direction(p.s, 0, rng);
  for (int start = 0; start < options.starts; ++start) one_start(p, starting_direction(p.s, start, rng), start, options, rng, best);
  if (options.dither > 0) {
    dithered_search(p, options, MatrixXcd(), 300, best);
    dithered_at_least_real(p, best);
  }
  return finished(p, best);
}

LowerBound mu_lower_bound_from(const MatrixXcd& M, const BlockStructure& structure, const MatrixXcd& Q,
                               const LowerBoundOptions& options, const MatrixXcd& dithered_from) {
  structure.require_fits(int(M.rows()), int(M.cols()), "mu_lower_bound_from: M");
  require_dither(options.dither, structure, "mu_lower_bound_from");
  const Problem p(M, structure, options.real_tolerance);
  require(Q.size() == 0 || (Q.rows() == p.s.n && Q.cols() == p.s.n), "mu_lower_bound_from: Q",
          "expected a " + std::to_string(p.s.n) + "×" + std::to_string(p.s.n) + " direction on the square structure (or none)");
  LowerBound best;
  best.direction = Q;
  if (Q.size() == 0) {
    // Nothing to continue (a neighbour with only a dithered bound): no real search.
  } else if (p.has_real) {
    // The neighbour's point was shrunk already: a few steps follow it.
    offer(p, Q, best);
    singular_set_search(p, Q, 8, best);
  } else {
    offer(p, Q, best);
    // The power iteration from the right vector of Q's top eigenvalue.
    Eigen::ComplexEigenSolver<MatrixXcd> eig(p.Ms * Q);
    Eigen::Index top = 0;
    for (Eigen::Index i = 1; i < p.s.n; ++i)
      if (std::abs(eig.eigenvalues()(i)) > std::abs(eig.eigenvalues()(top))) top = i;
    const VectorXcd b = Q * eig.eigenvectors().col(top);
    if (b.norm() > 0) offer(p, power_iteration(p.s, p.Ms, b.normalized(), 5 * options.iterations), best);
  }
  if (options.dither > 0) {
    if (dithered_from.size() > 0) dithered_search(p, options, dithered_from, 0, best);  // no real seed: the chain stays the plain one
    dithered_at_least_real(p, best);
  }
  return finished(p, best);
}

}  // namespace ambstudio::mu
