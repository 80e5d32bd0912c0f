#include "discrepancy/augmented_model.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "core/errors.hpp"
#include "discrepancy/effect_support.hpp"
#include "ident/innovations_model.hpp"
#include "lti/lyapunov.hpp"

namespace ambstudio::discrepancy {

const char* to_string(FeedbackFunction f) { return f == FeedbackFunction::Cube ? "cube" : "signed_square"; }

double evaluate(FeedbackFunction f, double v) { return f == FeedbackFunction::Cube ? v * v * v : std::abs(v) * v; }

double evaluate(const Polynomial& p, double x) {
  if (p.size() == 0) return x;
  double y = 0;
  for (Eigen::Index k = p.size() - 1; k >= 0; --k) y = (y + p[k]) * x;  // Horner, no constant term
  return y;
}

double play(double previous, double x, double width) {
  return std::min(std::max(previous, x - 0.5 * width), x + 0.5 * width);
}

namespace {
double clip(const Clip& c, double v) { return std::min(std::max(v, c.lower), c.upper); }

void check_paths(const AugmentedModel& m) {
  for (const ParallelPath& p : m.paths) {
    require(p.input >= 0 && p.input < m.num_inputs() && p.output >= 0 && p.output < m.num_outputs(), "augmented model",
            "a parallel path's input or output is out of range");
    require(p.path.num_inputs() == 1 && p.path.num_outputs() == 1 && p.path.is_discrete() &&
                std::abs(p.path.Ts() - m.core.Ts()) <= 1e-9 * m.core.Ts(),
            "augmented model", "a parallel path must be discrete, SISO and at the core's Ts");
  }
}

void check_shapes(const AugmentedModel& m, const Eigen::MatrixXd& u) {
  const int inputs = m.num_inputs(), outputs = m.num_outputs();
  require(m.core.is_discrete(), "augmented model", "the core must be discrete");
  require(u.cols() == inputs, "augmented model",
          "the data has " + std::to_string(u.cols()) + " inputs, the model " + std::to_string(inputs));
  require(m.core.num_inputs() == inputs + static_cast<int>(m.feedback.size()) && m.core.num_outputs() == outputs,
          "augmented model", "the core's inputs must be the data's and one per feedback channel");
  for (const Feedback& f : m.feedback) require(f.output >= 0 && f.output < outputs, "augmented model", "feedback output");
  if (!m.feedback.empty())
    require(m.core.D().rightCols(static_cast<Eigen::Index>(m.feedback.size())).isZero(0.0), "augmented model",
            "a feedback channel with feedthrough is an algebraic loop");
  check_paths(m);
  if (m.predicts())
    require(m.correction.rows() == m.core.num_states() && m.correction.cols() == outputs, "augmented model",
            "the prediction gain must be (core) states × outputs");
}

void check_measured(const AugmentedModel& m, const Eigen::MatrixXd& u, const Eigen::MatrixXd& measured) {
  if (!m.predicts()) return;
  require(measured.rows() == u.rows() && measured.cols() == m.num_outputs(), "augmented model",
          "a model that predicts (its core is unstable) needs the measured outputs, " + std::to_string(u.rows()) +
              " × " + std::to_string(m.num_outputs()) + ", got " + std::to_string(measured.rows()) + " × " +
              std::to_string(measured.cols()));
}

/// The prediction gain over the states of core_with_paths: the parallel paths are stable and not corrected.
Eigen::MatrixXd full_correction(const AugmentedModel& m, Eigen::Index states) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(states, m.num_outputs());
  if (m.predicts()) K.topRows(m.correction.rows()) = m.correction;
  return K;
}

/// One output stage on the lagged linear output ylag at time t; `hold` is its play state (updated).
double output_stage(const OutputStage& s, double ylag, double t, double& hold, bool first) {
  hold = first ? ylag : play(hold, ylag, s.play);
  double out = (1 + s.gain_rate * t) * clip(s.clip, evaluate(s.polynomial, hold)) + s.bias + s.drift * t;
  for (const Sinusoid& w : s.sinusoids)
    out += w.cosine * std::cos(2 * M_PI * w.frequency_hz * t) + w.sine * std::sin(2 * M_PI * w.frequency_hz * t);
  return out;
}

/// An orthonormal basis V of the invariant subspace of A's eigenvalues with |λ| ≥ 1 (A V = V Aᵤ), from the
/// real and imaginary parts of their eigenvectors.
Eigen::MatrixXd unstable_subspace(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  std::vector<Eigen::VectorXd> columns;
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    const std::complex<double> l = es.eigenvalues()[k];
    if (std::abs(l) < 1 || l.imag() < 0) continue;  // a conjugate pair once, by its upper member
    columns.push_back(es.eigenvectors().col(k).real());
    if (l.imag() > 0) columns.push_back(es.eigenvectors().col(k).imag());
  }
  Eigen::MatrixXd W(A.rows(), static_cast<Eigen::Index>(columns.size()));
  for (size_t c = 0; c < columns.size(); ++c) W.col(static_cast<Eigen::Index>(c)) = columns[c];
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(W);
  return qr.householderQ() * Eigen::MatrixXd::Identity(A.rows(), W.cols());
}
}  // namespace

AugmentedModel AugmentedModel::of(const lti::StateSpace& core) {
  AugmentedModel m;
  m.core = core;
  m.inputs.assign(static_cast<size_t>(core.num_inputs()), InputStage{});
  m.outputs.assign(static_cast<size_t>(core.num_outputs()), OutputStage{});
  return m;
}

Eigen::MatrixXd input_stage_outputs(const AugmentedModel& m, const Eigen::MatrixXd& u) {
  require(u.cols() == m.num_inputs(), "augmented model", "the data's inputs and the input stages disagree");
  Eigen::MatrixXd v(u.rows(), u.cols());
  for (Eigen::Index j = 0; j < u.cols(); ++j) {
    const InputStage& s = m.inputs[static_cast<size_t>(j)];
    double held = 0;
    for (Eigen::Index k = 0; k < u.rows(); ++k) {
      const double raw = u(std::max<Eigen::Index>(k - s.delay, 0), j);
      held = k == 0 ? raw : play(held, raw, s.play);
      v(k, j) = clip(s.clip, evaluate(s.polynomial, held));
    }
  }
  return v;
}

lti::StateSpace core_with_paths(const AugmentedModel& m) {
  const lti::StateSpace& g = m.core;
  if (m.paths.empty()) return g;
  check_paths(m);
  const Eigen::Index n0 = g.num_states();
  Eigen::Index n = n0;
  for (const ParallelPath& p : m.paths) n += p.path.num_states();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, g.num_inputs());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(g.num_outputs(), n), D = g.D();
  A.topLeftCorner(n0, n0) = g.A(), B.topRows(n0) = g.B(), C.leftCols(n0) = g.C();
  std::vector<lti::Signal> states = g.states();
  Eigen::Index at = n0;
  for (size_t q = 0; q < m.paths.size(); ++q) {
    const ParallelPath& p = m.paths[q];
    const Eigen::Index np = p.path.num_states();
    A.block(at, at, np, np) = p.path.A();
    B.block(at, p.input, np, 1) = p.path.B();
    C.block(p.output, at, 1, np) = p.path.C();
    D(p.output, p.input) += p.path.D()(0, 0);
    for (const lti::Signal& s : p.path.states()) states.push_back({"path" + std::to_string(q + 1) + "_" + s.name, s.unit});
    at += np;
  }
  lti::StateSpace out(A, B, C, D, g.Ts());
  out.set_inputs(g.inputs());
  out.set_outputs(g.outputs());
  out.set_states(std::move(states));
  out.meta = g.meta;
  return out;
}

lti::StateSpace AugmentedModel::response_core() const {
  const lti::StateSpace g = core_with_paths(*this);
  if (!predicts()) return g;
  const Eigen::MatrixXd K = full_correction(*this, g.num_states());
  lti::StateSpace p(g.A() - K * g.C(), g.B() - K * g.D(), g.C(), g.D(), g.Ts());
  p.set_inputs(g.inputs()), p.set_outputs(g.outputs()), p.set_states(g.states());
  return p;
}

Eigen::MatrixXd prediction_gain(const lti::StateSpace& core, const Eigen::VectorXd& output_spread) {
  const Eigen::MatrixXd &A = core.A(), &C = core.C();
  const Eigen::MatrixXd V = unstable_subspace(A), Au = V.transpose() * A * V, Cu = C * V;
  if ((A * V - V * Au).norm() > 1e-8 * std::max(1.0, A.norm()))
    throw NumericalFailure("prediction gain: the unstable modes do not separate (a defective eigenvalue)");
  const Eigen::MatrixXd Rinv = output_spread.array().square().inverse().matrix().asDiagonal();
  // With no process noise the filter's predicted information Y = P⁻¹ on the unstable modes obeys
  // Y = Aᵤ⁻ᵀ (Y + Cᵤᵀ R⁻¹ Cᵤ) Aᵤ⁻¹, a Stein equation in the stable Aᵤ⁻ᵀ; Y singular = a mode y does not see.
  const Eigen::MatrixXd F = Au.inverse().transpose();
  const Eigen::MatrixXd Y = lti::solve_discrete_lyapunov(F, F * Cu.transpose() * Rinv * Cu * F.transpose());
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(0.5 * (Y + Y.transpose()));
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 1e-12 * ldlt.vectorD().maxCoeff())
    throw NumericalFailure("prediction gain: an unstable mode that no output sees (undetectable)");
  const Eigen::MatrixXd Pu = ldlt.solve(Eigen::MatrixXd::Identity(Y.rows(), Y.cols()));
  const Eigen::MatrixXd R = output_spread.array().square().matrix().asDiagonal();
  // K = A P Cᵀ (C P Cᵀ + R)⁻¹ with P = V Pᵤ Vᵀ and A V = V Aᵤ.
  return V * Au * Pu * Cu.transpose() * (Cu * Pu * Cu.transpose() + R).inverse();
}

Eigen::MatrixXd simulate(const AugmentedModel& m, const Eigen::MatrixXd& u, Eigen::Index first_sample,
                         const Eigen::MatrixXd& measured, const Eigen::VectorXd& x0) {
  check_shapes(m, u);
  check_measured(m, u, measured);
  const Eigen::Index N = u.rows();
  const int ni = m.num_inputs(), no = m.num_outputs(), nf = static_cast<int>(m.feedback.size());
  const lti::StateSpace core = core_with_paths(m);
  const Eigen::MatrixXd &A = core.A(), &B = core.B(), &C = core.C(), &D = core.D();
  const Eigen::MatrixXd Du = D.leftCols(ni), u_eff = input_stage_outputs(m, u);
  const double Ts = core.Ts();
  require(x0.size() == 0 || x0.size() == A.rows(), "augmented model",
          "the initial state must have one entry per state of the core and its parallel paths");
  const Eigen::MatrixXd K = full_correction(m, A.rows());
  Eigen::VectorXd x = x0.size() ? x0 : Eigen::VectorXd::Zero(A.rows()), v(ni + nf), ylin(no), lag = Eigen::VectorXd::Zero(no);
  Eigen::VectorXd hold = Eigen::VectorXd::Zero(no);
  Eigen::MatrixXd y(N, no);
  for (Eigen::Index k = 0; k < N; ++k) {
    v.head(ni) = u_eff.row(k).transpose();
    ylin.noalias() = C * x + Du * v.head(ni);
    const double t = static_cast<double>(first_sample + k) * Ts;
    for (int i = 0; i < no; ++i) {
      const OutputStage& s = m.outputs[static_cast<size_t>(i)];
      lag[i] = k == 0 ? ylin[i] : s.lag_pole * lag[i] + (1 - s.lag_pole) * ylin[i];
      y(k, i) = output_stage(s, lag[i], t, hold[i], k == 0);
    }
    Eigen::VectorXd x_free = A * x + B.leftCols(ni) * v.head(ni);
    if (m.predicts()) x_free.noalias() += K * (measured.row(k) - y.row(k)).transpose();
    if (nf == 0) {
      x = x_free;
    } else {
      // The restoring force over [k, k + 1] of the output at mid-interval, ψ(½(y[k] + y[k+1])): a force of
      // y[k] alone lags half a sample, which on a stiff spring is negative damping (a hardening spring at
      // a few times the linear stiffness then diverges at 20 samples per period). Fixed-point iterations
      // from the explicit value; y[k+1] = C x[k+1] moves by C B_w per unit of w, a small one-step response.
      for (int f = 0; f < nf; ++f)
        v[ni + f] = evaluate(m.feedback[static_cast<size_t>(f)].function, ylin[m.feedback[static_cast<size_t>(f)].output] - m.feedback[static_cast<size_t>(f)].offset);
      for (int it = 0; it < 4; ++it) {
        const Eigen::VectorXd y_next = C * (x_free + B.rightCols(nf) * v.tail(nf));
        for (int f = 0; f < nf; ++f) {
          const Feedback& fb = m.feedback[static_cast<size_t>(f)];
          v[ni + f] = evaluate(fb.function, 0.5 * (ylin[fb.output] + y_next[fb.output]) - fb.offset);
        }
      }
      x = x_free + B.rightCols(nf) * v.tail(nf);
    }
    if (!x.allFinite()) {
      throw NumericalFailure("augmented model: the simulated state became non-finite at sample " +
                             std::to_string(first_sample + k) + " (the model diverges on this input)");
    }
  }
  return y;
}

Eigen::VectorXd estimate_initial_state(const AugmentedModel& m, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                                       Eigen::Index first_sample, Eigen::Index horizon) {
  const Eigen::Index n = core_with_paths(m).num_states(), T = std::min(horizon, u.rows());
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
  if (n == 0 || T < n) return x0;
  const Eigen::MatrixXd uh = u.topRows(T), yh = y.topRows(T), mh = m.predicts() ? yh : Eigen::MatrixXd();
  const Eigen::VectorXd weight = support::spreads(yh).cwiseInverse();
  const auto error = [&](const Eigen::VectorXd& x) {
    const Eigen::MatrixXd e = (yh - simulate(m, uh, first_sample, mh, x)) * weight.asDiagonal();
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(e.data(), e.size()));
  };
  const Eigen::VectorXd e0 = error(x0);
  // Steps of each state whose free response through C is about the outputs' spread: small enough for the
  // stages' clips, large enough against rounding.
  const lti::StateSpace core = m.response_core();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd free = weight.asDiagonal() * core.C();
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(T, 50); ++k, free = free * core.A())
    g = g.cwiseMax(free.cwiseAbs().colwise().maxCoeff().transpose());
  Eigen::MatrixXd J(e0.size(), n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXd x = x0;
    x[j] = g[j] > 0 ? 1 / g[j] : 1.0;
    J.col(j) = (e0 - error(x)) / x[j];  // ∂ŷ/∂x0_j, normalised
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(J);
  Eigen::VectorXd best = x0, e = e0;
  double best_cost = e0.squaredNorm();
  for (int step = 0; step < 2; ++step) {
    const Eigen::VectorXd x = best + cod.solve(e);
    try {
      const Eigen::VectorXd ex = error(x);
      if (!(ex.squaredNorm() < best_cost)) break;
      best = x, e = ex, best_cost = ex.squaredNorm();
    } catch (const NumericalFailure&) {
      break;
    }
  }
  return best;
}

Eigen::Index transient_samples(const AugmentedModel& m, Eigen::Index cap) {
  const lti::StateSpace core = m.response_core();
  const double r = ident::spectral_radius(core.A());
  if (core.num_states() == 0 || r < 1e-12) return 0;
  if (r >= 1) return cap;
  return std::min<Eigen::Index>(cap, static_cast<Eigen::Index>(std::ceil(std::log(0.01) / std::log(r))));
}

}  // namespace ambstudio::discrepancy
