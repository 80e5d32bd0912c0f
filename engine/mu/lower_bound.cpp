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

// The eigenvalue of M Q the ascent pursues (the largest in modulus when every block is complex, which a
// common phase rotation can make real; otherwise the one with the largest real part), with its right and
// left eigenvectors.
struct Eigenpair {
  cd value;
  VectorXcd right, left;
};

Eigenpair target_eigenpair(const MatrixXcd& MQ, bool has_real) {
  Eigen::ComplexEigenSolver<MatrixXcd> eig(MQ);
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < MQ.rows(); ++i) {
    const cd a = eig.eigenvalues()(i), b = eig.eigenvalues()(best);
    if (has_real ? a.real() > b.real() : std::abs(a) > std::abs(b)) best = i;
  }
  const MatrixXcd V = eig.eigenvectors();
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
LowerBound phase_search(const MatrixXcd& M, const BlockStructure& structure, const detail::SquareStructure& s,
                        const MatrixXcd& Ms, const MatrixXcd& Q, double real_tolerance) {
  LowerBound best;
  const int samples = 48;
  auto im = [&](double theta) { return detail::top_eigenvalue(Ms * rotate_complex_blocks(s, Q, theta)).imag(); };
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
      const LowerBound c = certify_direction(M, structure, rotate_complex_blocks(s, Q, 0.5 * (lo + hi)), real_tolerance);
      if (c.value > best.value) best = c;
    }
    prev = cur;
  }
  return best;
}

// Newton's method on the equation λ(d) = 1 for an eigenvalue λ of M Δ(d), Δ = diag(d_b U_b) with
// U_b = I for scalar blocks and the start's unit block for full ones, d_b real for real blocks and complex
// otherwise: the minimum-norm step through the two real equations Re, Im (∂λ/∂d_b = y* M E_b U_b x / y* x,
// times j for an imaginary part); then shrinking max |d_b| while re-projecting. Any point on that set
// certifies 1/max |d_b|. This is what finds real (and mixed) μ, where no eigenvalue of M Q is real at the
// vertices the power iteration visits.
LowerBound singular_set_projection(const MatrixXcd& M, const BlockStructure& structure, const detail::SquareStructure& s,
                                   const MatrixXcd& Ms, const MatrixXcd& Q, double real_tolerance, int shrink_steps) {
  const int k = int(s.blocks.size());
  std::vector<MatrixXcd> shape(k);
  VectorXcd d(k);
  for (int i = 0; i < k; ++i) {
    const auto& b = s.blocks[i];
    const MatrixXcd q = Q.block(b.offset, b.offset, b.size, b.size);
    const bool full = b.kind == BlockKind::FullComplex;
    shape[i] = full ? q : MatrixXcd::Identity(b.size, b.size);
    d(i) = full ? cd(1, 0) : (b.kind == BlockKind::RepeatedReal ? cd(q(0, 0).real(), 0) : q(0, 0));
  }
  auto delta_of = [&](const VectorXcd& v) {
    MatrixXcd D = MatrixXcd::Zero(s.n, s.n);
    for (int i = 0; i < k; ++i) D.block(s.blocks[i].offset, s.blocks[i].offset, s.blocks[i].size, s.blocks[i].size) = v(i) * shape[i];
    return D;
  };
  std::vector<int> column;  // first Jacobian column of each block (real: one, complex: two)
  int columns = 0;
  for (int i = 0; i < k; ++i) column.push_back(columns), columns += s.blocks[i].kind == BlockKind::RepeatedReal ? 1 : 2;
  // Moves v onto the singular set; false if Newton does not converge.
  auto project = [&](VectorXcd& v) {
    for (int it = 0; it < 40; ++it) {
      Eigen::ComplexEigenSolver<MatrixXcd> eig(Ms * delta_of(v));
      Eigen::Index near = 0;
      for (Eigen::Index i = 1; i < s.n; ++i)
        if (std::abs(eig.eigenvalues()(i) - 1.0) < std::abs(eig.eigenvalues()(near) - 1.0)) near = i;
      const cd residual = 1.0 - eig.eigenvalues()(near);
      if (std::abs(residual) < 1e-13) return true;
      const MatrixXcd V = eig.eigenvectors();
      const VectorXcd x = V.col(near), y = detail::left_eigenvector(V, near);
      const cd yx = y.dot(x);
      Eigen::MatrixXd J(2, columns);
      for (int i = 0; i < k; ++i) {
        const auto& b = s.blocks[i];
        const cd c = y.dot(Ms.middleCols(b.offset, b.size) * (shape[i] * x.segment(b.offset, b.size))) / yx;
        J(0, column[i]) = c.real(), J(1, column[i]) = c.imag();
        if (b.kind != BlockKind::RepeatedReal) J(0, column[i] + 1) = -c.imag(), J(1, column[i] + 1) = c.real();  // j·c
      }
      Eigen::VectorXd step = J.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(Eigen::Vector2d(residual.real(), residual.imag()));
      if (!step.allFinite()) return false;
      const double cap = 0.5 * std::max(1.0, v.norm());
      if (step.norm() > cap) step *= cap / step.norm();
      for (int i = 0; i < k; ++i)
        v(i) += s.blocks[i].kind == BlockKind::RepeatedReal ? cd(step(column[i]), 0) : cd(step(column[i]), step(column[i] + 1));
    }
    return false;
  };
  LowerBound best;
  // Scaled so that the top eigenvalue has modulus 1: Newton starts near the set.
  const double top = std::abs(detail::top_eigenvalue(Ms * delta_of(d)));
  if (!(top > 0)) return best;
  d /= top;
  if (!project(d)) return best;
  auto certify = [&](const VectorXcd& on_set) {
    const double norm = on_set.cwiseAbs().maxCoeff();
    if (!(norm > 0)) return;
    const LowerBound c = certify_direction(M, structure, delta_of(on_set / norm), real_tolerance);
    if (c.value > best.value) best = c;
  };
  certify(d);
  double shrink = 0.9;
  for (int step = 0; step < shrink_steps && shrink < 0.9999; ++step) {
    VectorXcd trial = d;
    const double norm = trial.cwiseAbs().maxCoeff();
    for (int i = 0; i < k; ++i)  // clip the largest entries to shrink·norm
      if (std::abs(trial(i)) > shrink * norm) trial(i) *= shrink * norm / std::abs(trial(i));
    if (project(trial) && trial.cwiseAbs().maxCoeff() < norm) {
      d = trial;
      certify(d);
    } else {
      shrink = 1 - 0.5 * (1 - shrink);  // a gentler clip
    }
  }
  return best;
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

LowerBound certify_direction(const MatrixXcd& M, const BlockStructure& structure, const MatrixXcd& Q,
                             double real_tolerance) {
  const detail::SquareStructure s(structure);
  const MatrixXcd Ms = s.pad(M);
  LowerBound out;
  out.direction = Q;
  const double q_norm = s.block_norm(Q);
  if (!(q_norm > 0)) return out;
  Eigen::ComplexEigenSolver<MatrixXcd> eig(Ms * Q, false);
  const bool has_real = structure.has_real_blocks();
  cd best(0, 0);
  for (Eigen::Index i = 0; i < Ms.rows(); ++i) {
    const cd l = eig.eigenvalues()(i);
    if (has_real && std::abs(l.imag()) > real_tolerance * std::abs(l)) continue;
    if (std::abs(l) > std::abs(best)) best = l;
  }
  if (std::abs(best) == 0) return out;
  // Δ = Q/λ singularises I − M Δ (λ is an eigenvalue of M Q). Without real blocks λ's phase goes into Δ;
  // with them λ is real up to the tolerance and its real part is used.
  const cd lambda = has_real ? cd(best.real(), 0) : best;
  const MatrixXcd square_delta = Q / lambda;
  out.value = std::abs(lambda) / q_norm;
  out.perturbation = s.unpad(square_delta / (s.block_norm(square_delta) * out.value));
  const MatrixXcd I_minus = MatrixXcd::Identity(M.rows(), M.rows()) - M * out.perturbation;
  out.singularity_residual = Eigen::JacobiSVD<MatrixXcd>(I_minus).singularValues().tail(1)(0);
  return out;
}

LowerBound mu_lower_bound(const MatrixXcd& M, const BlockStructure& structure, const LowerBoundOptions& options) {
  structure.require_fits(int(M.rows()), int(M.cols()), "mu_lower_bound: M");
  if (!M.allFinite()) throw InvalidInput("mu_lower_bound: M has a non-finite entry; expected finite numbers");
  const detail::SquareStructure s(structure);
  const MatrixXcd Ms = s.pad(M);
  const bool has_real = structure.has_real_blocks();
  std::mt19937_64 rng(options.seed);
  LowerBound best;
  best.direction = starting_direction(s, 0, rng);
  for (int start = 0; start < options.starts; ++start) {
    MatrixXcd Q = starting_direction(s, start, rng);
    for (int it = 0; it < options.iterations; ++it) {
      const LowerBound candidate = certify_direction(M, structure, Q, options.real_tolerance);
      if (candidate.value > best.value) best = candidate;
      const Eigenpair p = target_eigenpair(Ms * Q, has_real);
      if (std::abs(p.value) == 0 || !p.left.allFinite() || !p.right.allFinite()) break;
      // Pursue λ's growth along its own phase when a rotation can make it real, else along +Re.
      const cd c = has_real ? cd(1, 0) : std::conj(p.value) / std::abs(p.value);
      const MatrixXcd next = ascent_step(s, Ms, p, c);
      if ((next - Q).norm() <= 1e-13 * s.n) break;
      Q = next;
    }
    if (!structure.all_real()) {
      VectorXcd b(s.n);
      for (int i = 0; i < s.n; ++i) b(i) = cd(std::normal_distribution<double>()(rng), std::normal_distribution<double>()(rng));
      const MatrixXcd Qp = power_iteration(s, Ms, b.normalized(), 5 * options.iterations);
      const LowerBound c = has_real ? phase_search(M, structure, s, Ms, Qp, options.real_tolerance)
                                    : certify_direction(M, structure, Qp, options.real_tolerance);
      if (c.value > best.value) best = c;
    }
    if (has_real && !structure.all_real()) {
      const LowerBound c = phase_search(M, structure, s, Ms, Q, options.real_tolerance);
      if (c.value > best.value) best = c;
    }
    if (has_real) {
      // From the ascent's end point (a vertex for the real blocks) and, for the later starts, a random
      // point of the box for them.
      MatrixXcd from = Q;
      for (const auto& b : s.blocks)
        if (start >= 2 && b.kind == BlockKind::RepeatedReal)
          from.block(b.offset, b.offset, b.size, b.size) =
              MatrixXcd::Identity(b.size, b.size) * std::uniform_real_distribution<double>(-1, 1)(rng);
      const LowerBound c = singular_set_projection(M, structure, s, Ms, from, options.real_tolerance, 300);
      if (c.value > best.value) best = c;
    }
  }
  return best;
}

LowerBound mu_lower_bound_from(const MatrixXcd& M, const BlockStructure& structure, const MatrixXcd& Q,
                               const LowerBoundOptions& options) {
  structure.require_fits(int(M.rows()), int(M.cols()), "mu_lower_bound_from: M");
  const detail::SquareStructure s(structure);
  const MatrixXcd Ms = s.pad(M);
  LowerBound best = certify_direction(M, structure, Q, options.real_tolerance);
  if (structure.has_real_blocks()) {
    // The neighbour's point was shrunk already: a few steps follow it.
    const LowerBound c = singular_set_projection(M, structure, s, Ms, Q, options.real_tolerance, 8);
    if (c.value > best.value) best = c;
  } else {
    // The power iteration from the right vector of Q's top eigenvalue.
    Eigen::ComplexEigenSolver<MatrixXcd> eig(Ms * Q);
    Eigen::Index top = 0;
    for (Eigen::Index i = 1; i < s.n; ++i)
      if (std::abs(eig.eigenvalues()(i)) > std::abs(eig.eigenvalues()(top))) top = i;
    const VectorXcd b = Q * eig.eigenvectors().col(top);
    if (b.norm() > 0) {
      const LowerBound c = certify_direction(M, structure, power_iteration(s, Ms, b.normalized(), 5 * options.iterations),
                                             options.real_tolerance);
      if (c.value > best.value) best = c;
    }
  }
  return best;
}

}  // namespace ambstudio::mu
