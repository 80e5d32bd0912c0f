#include "discrepancy/augmented_model.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "ident/innovations_model.hpp"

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
}

/// One output stage on the lagged linear output ylag at time t; `hold` is its play state (updated).
double output_stage(const OutputStage& s, double ylag, double t, double& hold, bool first) {
  hold = first ? ylag : play(hold, ylag, s.play);
  double out = (1 + s.gain_rate * t) * clip(s.clip, evaluate(s.polynomial, hold)) + s.bias + s.drift * t;
  for (const Sinusoid& w : s.sinusoids)
    out += w.cosine * std::cos(2 * M_PI * w.frequency_hz * t) + w.sine * std::sin(2 * M_PI * w.frequency_hz * t);
  return out;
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

Eigen::MatrixXd simulate(const AugmentedModel& m, const Eigen::MatrixXd& u, Eigen::Index first_sample) {
  check_shapes(m, u);
  const Eigen::Index N = u.rows();
  const int ni = m.num_inputs(), no = m.num_outputs(), nf = static_cast<int>(m.feedback.size());
  const lti::StateSpace core = core_with_paths(m);
  const Eigen::MatrixXd &A = core.A(), &B = core.B(), &C = core.C(), &D = core.D();
  const Eigen::MatrixXd Du = D.leftCols(ni), u_eff = input_stage_outputs(m, u);
  const double Ts = core.Ts();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows()), v(ni + nf), ylin(no), lag = Eigen::VectorXd::Zero(no);
  Eigen::VectorXd hold = Eigen::VectorXd::Zero(no);
  Eigen::MatrixXd y(N, no);
  for (Eigen::Index k = 0; k < N; ++k) {
    v.head(ni) = u_eff.row(k).transpose();
    ylin.noalias() = C * x + Du * v.head(ni);
    if (nf == 0) {
      x = A * x + B * v;
    } else {
      // The restoring force over [k, k + 1] of the output at mid-interval, ψ(½(y[k] + y[k+1])): a force of
      // y[k] alone lags half a sample, which on a stiff spring is negative damping (a hardening spring at
      // a few times the linear stiffness then diverges at 20 samples per period). Fixed-point iterations
      // from the explicit value; y[k+1] = C x[k+1] moves by C B_w per unit of w, a small one-step response.
      for (int f = 0; f < nf; ++f)
        v[ni + f] = evaluate(m.feedback[static_cast<size_t>(f)].function, ylin[m.feedback[static_cast<size_t>(f)].output] - m.feedback[static_cast<size_t>(f)].offset);
      const Eigen::VectorXd x_free = A * x + B.leftCols(ni) * v.head(ni);
      for (int it = 0; it < 4; ++it) {
        const Eigen::VectorXd y_next = C * (x_free + B.rightCols(nf) * v.tail(nf));
        for (int f = 0; f < nf; ++f) {
          const Feedback& fb = m.feedback[static_cast<size_t>(f)];
          v[ni + f] = evaluate(fb.function, 0.5 * (ylin[fb.output] + y_next[fb.output]) - fb.offset);
        }
      }
      x = x_free + B.rightCols(nf) * v.tail(nf);
    }
    const double t = static_cast<double>(first_sample + k) * Ts;
    for (int i = 0; i < no; ++i) {
      const OutputStage& s = m.outputs[static_cast<size_t>(i)];
      lag[i] = k == 0 ? ylin[i] : s.lag_pole * lag[i] + (1 - s.lag_pole) * ylin[i];
      y(k, i) = output_stage(s, lag[i], t, hold[i], k == 0);
    }
    if (!x.allFinite()) {
      throw NumericalFailure("augmented model: the simulated state became non-finite at sample " +
                             std::to_string(first_sample + k) + " (the model diverges on this input)");
    }
  }
  return y;
}

Eigen::Index transient_samples(const lti::StateSpace& core, Eigen::Index cap) {
  const double r = ident::spectral_radius(core.A());
  if (core.num_states() == 0 || r < 1e-12) return 0;
  if (r >= 1) return cap;
  return std::min<Eigen::Index>(cap, static_cast<Eigen::Index>(std::ceil(std::log(0.01) / std::log(r))));
}

}  // namespace ambstudio::discrepancy
