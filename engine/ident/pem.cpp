#include "ident/pem.hpp"

#include <unsupported/Eigen/LevenbergMarquardt>
#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>

#include "core/errors.hpp"
#include "ident/blas_kernels.hpp"
#include "ident/compressed_data.hpp"
#include "ident/modal_form.hpp"
#include "ident/signal_scaling.hpp"
#include "ident/validation.hpp"

namespace ambstudio::ident {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// The matrices of the parameter vector vec(A), vec(B), vec(C), [vec(D)], [vec(K)], [x0].
struct Matrices {
  MatrixXd A, B, C, D, K;
  VectorXd x0;
};

struct Layout {
  Index n, m, p;
  bool d, k, x0;
  Index size() const { return n * n + n * m + p * n + (d ? p * m : 0) + (k ? n * p : 0) + (x0 ? n : 0); }

  VectorXd pack(const Matrices& s) const {
    VectorXd v(size());
    Index at = 0;
    const auto put = [&](const MatrixXd& M) { v.segment(at, M.size()) = M.reshaped(); at += M.size(); };
    put(s.A), put(s.B), put(s.C);
    if (d) put(s.D);
    if (k) put(s.K);
    if (x0) put(s.x0);
    return v;
  }
  // Entries not in the vector keep the values of `fixed` (D and K of the start, or zero).
  Matrices unpack(const VectorXd& v, const Matrices& fixed) const {
    Matrices s = fixed;
    Index at = 0;
    const auto get = [&](MatrixXd& M) { M = v.segment(at, M.size()).reshaped(M.rows(), M.cols()); at += M.size(); };
    get(s.A), get(s.B), get(s.C);
    if (d) get(s.D);
    if (k) get(s.K);
    if (x0) {
      MatrixXd x = s.x0;
      get(x);
      s.x0 = x;
    }
    return s;
  }
};

// Orthonormal basis of the complement of the similarity orbit's tangent at `s` (data-driven local coordinates).
MatrixXd local_coordinates(const Layout& L, const Matrices& s) {
  const Index n = L.n;
  MatrixXd T(L.size(), n * n);
  Matrices z{MatrixXd::Zero(n, n), MatrixXd::Zero(n, L.m), MatrixXd::Zero(L.p, n), MatrixXd::Zero(L.p, L.m),
             MatrixXd::Zero(n, L.p), VectorXd::Zero(n)};
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i) {
      MatrixXd E = MatrixXd::Zero(n, n);
      E(i, j) = 1;
      Matrices t = z;  // d/dε of T = I + εE applied: A → T⁻¹AT, B → T⁻¹B, C → CT, K → T⁻¹K, x0 → T⁻¹x0
      t.A = s.A * E - E * s.A, t.B = -E * s.B, t.C = s.C * E;
      if (L.k) t.K = -E * s.K;
      if (L.x0) t.x0 = -E * s.x0;
      T.col(j * n + i) = L.pack(t);
    }
  Eigen::BDCSVD<MatrixXd> svd(T, Eigen::ComputeFullU);
  const Index rank = (svd.singularValues().array() > 1e-10 * std::max(1.0, svd.singularValues()(0))).count();
  return svd.matrixU().rightCols(L.size() - rank);
}

// Eigenvalues outside the unit circle reflected to 1/λ̄ (same frequency, inside), for a stable start.
MatrixXd stabilised(const MatrixXd& A) {
  Eigen::EigenSolver<MatrixXd> es(A);
  Eigen::VectorXcd lam = es.eigenvalues();
  for (auto& l : lam)
    if (std::abs(l) >= 1) l = std::abs(l) > 1.0001 ? 1.0 / std::conj(l) : 0.999 * l;
  const Eigen::MatrixXcd V = es.eigenvectors();
  return (V * lam.asDiagonal() * V.inverse()).real();
}

// Sᵀ ← Sᵀ Āᵀ + Fᵀ for the sensitivities S (n × nθ) held transposed, in Ā's modal coordinates S' = V⁻¹S
// (modal_form.hpp), or in the original ones when V is ill-conditioned.
class SensitivityTransition {
 public:
  explicit SensitivityTransition(const MatrixXd& Abar) : modal_(modal_form(Abar)), Abar_t_(Abar.transpose()) {
    if (modal_) V_inverse_ = modal_->V.partialPivLu().inverse();
  }
  MatrixXd to_modal(const MatrixXd& M) const { return modal_ ? MatrixXd(V_inverse_ * M) : M; }
  MatrixXd from_modal_on_the_right(const MatrixXd& C) const { return modal_ ? MatrixXd(C * modal_->V) : C; }

  void step(const MatrixXd& St, const Eigen::Map<const MatrixXd>& Ft, MatrixXd& next) const {
    if (!modal_) {
      next.noalias() = St.lazyProduct(Abar_t_) + Ft;
      return;
    }
    const ModalForm& f = *modal_;
    for (std::size_t k = 0; k < f.start.size(); ++k) {
      const Index o = f.start[k];
      const double a = f.a[k];
      if (f.size[k] == 1) {
        next.col(o) = a * St.col(o) + Ft.col(o);
      } else {  // rows o, o + 1 of Λ S' with the block [a b; −b a]
        const double b = f.b[k];
        next.col(o) = a * St.col(o) + b * St.col(o + 1) + Ft.col(o);
        next.col(o + 1) = a * St.col(o + 1) - b * St.col(o) + Ft.col(o + 1);
      }
    }
  }

 private:
  std::optional<ModalForm> modal_;
  MatrixXd Abar_t_, V_inverse_;
};

struct Evaluation {
  bool finite = false;
  MatrixXd R;  // compressed [J ε], (nθ + 1) columns
  double loss = 0;
};

class PemProblem {
 public:
  PemProblem(const Layout& L, const Matrices& start, const MatrixXd& u, const MatrixXd& y, const PemOptions& o)
      : L_(L), start_(start), vec0_(L.pack(start)), Q_(local_coordinates(L, start)), u_(u), y_(y), o_(o) {
    scale_ = (y.colwise().squaredNorm() / double(y.rows()) - y.colwise().mean().array().square().matrix())
                 .cwiseMax(1e-300).cwiseSqrt().cwiseInverse().transpose();
    precompute_directions();
  }
  Index parameters() const { return Q_.cols(); }
  Matrices matrices(const VectorXd& theta) const { return L_.unpack(vec0_ + Q_ * theta, start_); }
  const MatrixXd& basis() const { return Q_; }

  const Evaluation& evaluate(const VectorXd& theta) {
    if (cached_ok_ && theta == cached_theta_) return cached_;
    o_.cancel.throw_if_cancelled();
    cached_theta_ = theta;
    cached_ = compute(matrices(theta));
    cached_ok_ = true;
    ++evaluations_;
    if (o_.progress) o_.progress(std::min(1.0, double(evaluations_) / o_.max_evaluations), "PEM: Levenberg–Marquardt");
    return cached_;
  }
  int evaluations() const { return evaluations_; }

 private:
  // For every parameter direction: [ΔA ΔB ΔK] stacked (n·nθ × (n+m+p)), [ΔC ΔD] stacked (p·nθ × (n+m)), Δx0.
  void precompute_directions() {
    const Index n = L_.n, m = L_.m, p = L_.p, q = Q_.cols();
    G_ = MatrixXd::Zero(n * q, n + m + p);
    H_ = MatrixXd::Zero(p * q, n + m);
    dx0_ = MatrixXd::Zero(n, q);
    Matrices zero = start_;
    zero.A.setZero(), zero.B.setZero(), zero.C.setZero(), zero.D.setZero(), zero.K.setZero(), zero.x0.setZero();
    for (Index i = 0; i < q; ++i) {
      const Matrices d = L_.unpack(Q_.col(i), zero);
      G_.block(i * n, 0, n, n) = d.A, G_.block(i * n, n, n, m) = d.B, G_.block(i * n, n + m, n, p) = d.K;
      H_.block(i * p, 0, p, n) = d.C, H_.block(i * p, n, p, m) = d.D;
      dx0_.col(i) = d.x0;
    }
  }

  // One pass: the predictor x[k+1] = A x + B u + K e, e = y − C x − D u, and its sensitivities
  // S = ∂x/∂θ: S[k+1] = Ā S + ΔA x + ΔB u + ΔK e − K(ΔC x + ΔD u), Ā = A − KC, ∂e/∂θ = −C S − (ΔC x + ΔD u).
  // The forcing of every direction, [ΔA ΔB ΔK] z − K [ΔC ΔD 0] z with z = [x; u; e], is one matrix applied to
  // a chunk of z's (one product per chunk, by OpenBLAS), so that a sample costs only the recursion itself.
  // That runs on Sᵀ (a parameter per row, so that each step works on contiguous columns) in Ā's modal
  // coordinates S' = V⁻¹S: Ā S costs O(n nθ) a sample there instead of O(n² nθ), and ∂e/∂θ = −(C V) S' − ….
  Evaluation compute(const Matrices& s) const {
    Evaluation ev;
    const Index n = L_.n, m = L_.m, p = L_.p, q = Q_.cols(), N = y_.rows();
    const MatrixXd Abar = s.A - s.K * s.C;
    if (!(spectral_radius(Abar) < 1.0)) return ev;  // unstable predictor (or output error of an unstable plant)
    const SensitivityTransition transition(Abar);
    MatrixXd forcing(n * q, n + m + p);  // row a·q + i: state a of direction i's forcing, in modal coordinates
    for (Index i = 0; i < q; ++i) {
      MatrixXd fi = G_.middleRows(i * n, n);
      fi.leftCols(n + m) -= s.K * H_.block(i * p, 0, p, n + m);
      fi = transition.to_modal(fi);
      for (Index a = 0; a < n; ++a) forcing.row(a * q + i) = fi.row(a);
    }
    const MatrixXd CVt = transition.from_modal_on_the_right(s.C).transpose();
    CompressedData acc(q + 1);
    const Index chunk = std::min<Index>(o_.chunk_rows, N);
    MatrixXd Z(n + m + p, chunk), F(n * q, chunk), Hz(p * q, chunk), rows(chunk * p, q + 1);
    VectorXd x = s.x0.size() == n ? s.x0 : VectorXd::Zero(n), e(p), x_next(n);
    MatrixXd St = transition.to_modal(dx0_).transpose(), St_next(q, n), CSt(q, p);
    double sum = 0;
    for (Index k0 = 0; k0 < N; k0 += chunk) {
      const Index c = std::min(chunk, N - k0);
      for (Index r = 0; r < c; ++r) {
        const auto uk = u_.row(k0 + r).transpose();
        e.noalias() = y_.row(k0 + r).transpose() - s.C * x - s.D * uk;
        Z.col(r) << x, uk, e;
        rows.block(r * p, q, p, 1) = scale_.asDiagonal() * e;
        x_next.noalias() = s.A * x + s.B * uk + s.K * e;
        x.swap(x_next);
      }
      multiply(forcing, Z.leftCols(c), F.leftCols(c));
      multiply(H_, Z.topLeftCorner(n + m, c), Hz.leftCols(c));
      for (Index r = 0; r < c; ++r) {
        const Eigen::Map<const MatrixXd> h(Hz.col(r).data(), p, q), ft(F.col(r).data(), q, n);
        // lazyProduct: for these small operands the general (packing, blocked) product cost twice the arithmetic.
        CSt.noalias() = St.lazyProduct(CVt);
        rows.block(r * p, 0, p, q) = -(scale_.asDiagonal() * (CSt.transpose() + h));
        transition.step(St, ft, St_next);
        St.swap(St_next);
      }
      sum += rows.col(q).head(c * p).squaredNorm();
      acc.add_rows(rows.topRows(c * p));
    }
    ev.finite = std::isfinite(sum) && acc.R().allFinite();
    ev.R = acc.R();
    ev.loss = sum / double(N);
    return ev;
  }

  Layout L_;
  Matrices start_;
  VectorXd vec0_;
  MatrixXd Q_;
  const MatrixXd& u_;
  const MatrixXd& y_;
  const PemOptions& o_;
  VectorXd scale_;
  MatrixXd G_, H_, dx0_;
  VectorXd cached_theta_;
  Evaluation cached_;
  bool cached_ok_ = false;
  int evaluations_ = 0;
};

// The problem the optimiser sees: nθ + 1 residuals [r₁; r₂] with Jacobian [R₁₁; 0], the compressed [J ε].
struct CompressedFunctor : Eigen::DenseFunctor<double> {
  CompressedFunctor(PemProblem& problem, int q) : Eigen::DenseFunctor<double>(q, q + 1), pr(problem) {}
  int operator()(const VectorXd& theta, VectorXd& fvec) {
    const Evaluation& ev = pr.evaluate(theta);
    fvec = VectorXd::Zero(values());
    if (!ev.finite) fvec.setConstant(1e100);  // the step is rejected: its "reduction" is negative
    else fvec.head(ev.R.rows()) = ev.R.col(inputs());
    return 0;
  }
  int df(const VectorXd& theta, MatrixXd& fjac) {
    const Evaluation& ev = pr.evaluate(theta);
    fjac = MatrixXd::Zero(values(), inputs());
    fjac.topRows(ev.R.rows()) = ev.R.leftCols(inputs());
    return 0;
  }
  PemProblem& pr;
};

const char* termination(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (s) {
    case RelativeReductionTooSmall: return "relative reduction below tolerance";
    case RelativeErrorTooSmall: return "relative step below tolerance";
    case RelativeErrorAndReductionTooSmall: return "relative reduction and step below tolerance";
    case CosinusTooSmall: return "gradient orthogonal to the residuals";
    case TooManyFunctionEvaluation: return "evaluation limit reached";
    case FtolTooSmall:
    case XtolTooSmall:
    case GtolTooSmall: return "no further reduction possible at machine precision";
    default: return "stopped";
  }
}

}  // namespace

const char* to_string(PemFocus f) { return f == PemFocus::Prediction ? "prediction" : "simulation"; }

namespace {

// pem_refine on signals of unit spread, `start` a model of them (SignalScaling).
PemResult refine_scaled(const InnovationsModel& start, const MatrixXd& u, const MatrixXd& y, bool feedthrough,
                        const PemOptions& o) {
  const lti::StateSpace& g = start.plant;
  require(u.allFinite() && y.allFinite(), "PEM", "the data contain NaN or Inf");
  require(o.max_evaluations >= 1 && o.tolerance > 0 && o.chunk_rows >= 1, "PEM",
          "max_evaluations, tolerance and chunk_rows must be positive");
  const bool prediction = o.focus == PemFocus::Prediction;
  const Layout L{g.num_states(), g.num_inputs(), g.num_outputs(), feedthrough, prediction, o.estimate_initial_state};
  Matrices s{g.A(), g.B(), g.C(), g.D(), prediction ? start.K : MatrixXd::Zero(L.n, L.p), VectorXd::Zero(L.n)};
  if (!prediction && spectral_radius(s.A) >= 1) s.A = stabilised(s.A);
  if (prediction && !(spectral_radius(s.A - s.K * s.C) < 1))
    throw NumericalFailure("PEM: the start model's one-step predictor A − KC is unstable");
  const InnovationsModel start_model{lti::StateSpace(s.A, s.B, s.C, s.D, g.Ts()), s.K, start.noise_covariance};
  if (o.estimate_initial_state) {
    MatrixXd uy(u.rows(), L.m + L.p);
    uy << u, y;
    s.x0 = estimate_initial_state(start_model.predictor(), uy, y);
  }
  PemProblem problem(L, s, u, y, o);
  const Index q = problem.parameters();
  require(y.size() > q + 1, "PEM",
          std::to_string(q) + " parameters need more than " + std::to_string(y.size()) + " output samples");
  const Evaluation first = problem.evaluate(VectorXd::Zero(q));
  if (!first.finite) throw NumericalFailure("PEM: the start model's criterion is not finite");
  const double before = first.loss;

  CompressedFunctor f(problem, static_cast<int>(q));
  Eigen::LevenbergMarquardt<CompressedFunctor> lm(f);
  lm.setMaxfev(o.max_evaluations);
  lm.setFtol(o.tolerance);
  lm.setXtol(o.tolerance);
  VectorXd theta = VectorXd::Zero(q);
  const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(theta);
  const Evaluation last = problem.evaluate(theta);

  const bool improved = last.finite && last.loss < before;
  if (!improved) theta.setZero();
  const Evaluation& at = improved ? last : problem.evaluate(theta);
  const Matrices r = problem.matrices(theta);
  InnovationsModel model{lti::StateSpace(r.A, r.B, r.C, r.D, g.Ts()), r.K, start.noise_covariance};
  model.plant.meta = g.meta;
  const MatrixXd e = y - predict(model, u, y, 1, r.x0);
  model.noise_covariance = e.transpose() * e / double(y.rows());

  PemResult res{model, r.x0, before, at.loss, improved, problem.evaluations(), static_cast<int>(q), {}, {}, {}};
  const MatrixXd R11 = at.R.topLeftCorner(q, q);
  const Eigen::VectorXd diag = R11.diagonal().cwiseAbs();
  if (q > 0 && diag.minCoeff() > 1e-10 * diag.maxCoeff()) {
    const double sigma2 = at.loss * double(y.rows()) / double(y.size() - q);
    const MatrixXd Rinv = R11.triangularView<Eigen::Upper>().solve(MatrixXd::Identity(q, q));
    res.covariance = problem.basis() * (sigma2 * Rinv * Rinv.transpose()) * problem.basis().transpose();
    res.covariance_note = "σ̂²(JᵀJ)⁻¹ in data-driven local coordinates, mapped to the matrix entries";
  } else {
    res.covariance_note = "not provided: the Gauss–Newton matrix is singular at the result (parameters not identifiable)";
  }
  res.description = std::string("PEM, ") + to_string(o.focus) + " focus, " + std::to_string(q) +
                    " parameters in data-driven local coordinates, Levenberg–Marquardt: " + termination(status) + ", " +
                    std::to_string(res.evaluations) + " evaluations" + (improved ? "" : ", start kept (no reduction)");
  return res;
}

}  // namespace

PemResult pem_refine(const InnovationsModel& start, const MatrixXd& u, const MatrixXd& y, bool feedthrough,
                     const PemOptions& o) {
  const lti::StateSpace& g = start.plant;
  require(u.cols() == g.num_inputs() && y.cols() == g.num_outputs() && u.rows() == y.rows(), "PEM",
          "the data's inputs and outputs do not match the start model");
  const SignalScaling sc = SignalScaling::of(u, y);
  PemResult r = refine_scaled(sc.to_scaled_units(start), sc.scaled_inputs(u), sc.scaled_outputs(y), feedthrough, o);
  r.model = sc.to_signal_units(r.model);  // the state is the same, so x0 is too; V is normalised by σ_y already
  if (r.covariance.size() > 0) {
    // Each entry's factor from the scaled model to the signals' units (as to_signal_units), in the layout's order.
    const Index n = g.num_states(), m = g.num_inputs(), p = g.num_outputs();
    const VectorXd su_inv = sc.u.cwiseInverse(), sy_inv = sc.y.cwiseInverse();
    const Layout L{n, m, p, feedthrough, o.focus == PemFocus::Prediction, o.estimate_initial_state};
    const Matrices factor{MatrixXd::Ones(n, n),
                          MatrixXd::Ones(n, m) * su_inv.asDiagonal(),
                          sc.y.asDiagonal() * MatrixXd::Ones(p, n),
                          sc.y.asDiagonal() * MatrixXd::Ones(p, m) * su_inv.asDiagonal(),
                          MatrixXd::Ones(n, p) * sy_inv.asDiagonal(),
                          VectorXd::Ones(n)};
    const VectorXd f = L.pack(factor);
    r.covariance = f.asDiagonal() * r.covariance * f.asDiagonal();
  }
  r.description += ", on signals scaled to unit spread";
  return r;
}

}  // namespace ambstudio::ident
