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

namespace {
double clip(const Clip& c, double v) { return std::min(std::max(v, c.lower), c.upper); }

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
}
}  // namespace

AugmentedModel AugmentedModel::of(const lti::StateSpace& core) {
  AugmentedModel m;
  m.core = core;
  m.inputs.assign(static_cast<size_t>(core.num_inputs()), InputStage{});
  m.outputs.assign(static_cast<size_t>(core.num_outputs()), OutputStage{});
  return m;
}

Eigen::MatrixXd simulate(const AugmentedModel& m, const Eigen::MatrixXd& u, Eigen::Index first_sample) {
  check_shapes(m, u);
  const Eigen::Index N = u.rows();
  const int ni = m.num_inputs(), no = m.num_outputs(), nf = static_cast<int>(m.feedback.size());
  const Eigen::MatrixXd &A = m.core.A(), &B = m.core.B(), &C = m.core.C(), &D = m.core.D();
  const Eigen::MatrixXd Du = D.leftCols(ni);
  const double Ts = m.core.Ts();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows()), v(ni + nf), ylin(no), lag = Eigen::VectorXd::Zero(no);
  Eigen::MatrixXd y(N, no);
  for (Eigen::Index k = 0; k < N; ++k) {
    for (int j = 0; j < ni; ++j) {
      const InputStage& s = m.inputs[static_cast<size_t>(j)];
      const double raw = u(std::max<Eigen::Index>(k - s.delay, 0), j);
      v[j] = clip(s.clip, evaluate(s.polynomial, raw));
    }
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
      double out = clip(s.clip, evaluate(s.polynomial, lag[i])) + s.bias + s.drift * t;
      for (const Sinusoid& w : s.sinusoids)
        out += w.cosine * std::cos(2 * M_PI * w.frequency_hz * t) + w.sine * std::sin(2 * M_PI * w.frequency_hz * t);
      y(k, i) = out;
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
