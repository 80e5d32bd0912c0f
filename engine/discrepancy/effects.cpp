// The effect library (effect.hpp). Each class: its evidence (which signature findings make it plausible) and
// its fit. Parameters that enter linearly are solved by least squares; the others start from a closed-form
// or grid guess and are refined by fit_by_simulation.
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "discrepancy/effect.hpp"
#include "discrepancy/effect_support.hpp"
#include "lti/frequency_response.hpp"
#include "lti/simulate.hpp"

namespace ambstudio::discrepancy {
namespace support {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string num(double v) { return format_number(v, 3); }

std::string finding(const std::string& what, double value, double threshold) {
  std::string s = what;
  s += " = ";
  s += num(value);
  s += std::abs(value) > threshold ? " beyond ±" : " within ±";
  s += num(threshold);
  return s;
}

/// Standard deviation of each column (1 for a constant one): the residual's normalisation.
VectorXd spreads(const MatrixXd& y) {
  VectorXd s(y.cols());
  for (Index i = 0; i < y.cols(); ++i) {
    const double v = std::sqrt((y.col(i).array() - y.col(i).mean()).square().mean());
    s[i] = v > 0 ? v : 1.0;
  }
  return s;
}

/// Least squares y ≈ X θ over the scored rows.
VectorXd least_squares(const MatrixXd& X, const VectorXd& y, Index skip) {
  const Index n = X.rows() - skip;
  return X.bottomRows(n).colPivHouseholderQr().solve(y.tail(n));
}

std::string output_name(const FitContext& c, int i) { return c.model.core.outputs()[static_cast<size_t>(i)].name; }
std::string input_name(const FitContext& c, int j) { return c.model.core.inputs()[static_cast<size_t>(j)].name; }

bool any_input_correlation(const ResidualSignature& s, Evidence& e) {
  for (const OutputSignature& o : s.outputs)
    for (const InputCorrelation& c : o.inputs) {
      e.findings.push_back(finding("peak cross-correlation of the residual of " + o.output + " with " + c.input + " (lag " +
                                       std::to_string(c.lag) + ")",
                                   c.peak, c.band));
      e.plausible = e.plausible || c.significant;
    }
  return e.plausible;
}

}  // namespace support

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using namespace support;

const OutputSignature& output_of(const ResidualSignature& s, int i) { return s.outputs[static_cast<size_t>(i)]; }

struct SimulationFunctor : Eigen::DenseFunctor<double> {
  SimulationFunctor(const std::function<AugmentedModel(const VectorXd&)>& b, const FitContext& c, const VectorXd& sc)
      : Eigen::DenseFunctor<double>(static_cast<int>(sc.size()),
                                    static_cast<int>((c.y.rows() - c.skip) * c.y.cols())),
        build(b), ctx(c), scale(sc), sigma(spreads(c.y.bottomRows(c.y.rows() - c.skip))) {}
  int operator()(const VectorXd& theta, VectorXd& f) const {
    ctx.cancel.throw_if_cancelled();
    f.resize(values());
    try {
      const MatrixXd e = ctx.y - simulate(build(theta), ctx.u, ctx.first_sample, ctx.y);
      const Index n = ctx.y.rows() - ctx.skip;
      for (Index i = 0; i < e.cols(); ++i) f.segment(i * n, n) = e.col(i).tail(n) / sigma[i];
      if (!f.allFinite()) f.setConstant(1e100);
    } catch (const NumericalFailure&) {
      f.setConstant(1e100);  // a diverging trial step: LM rejects it
    }
    return 0;
  }
  int df(const VectorXd& theta, MatrixXd& J) const {
    VectorXd f0, f1;
    (*this)(theta, f0);
    J.resize(values(), inputs());
    for (Index k = 0; k < theta.size(); ++k) {
      VectorXd t = theta;
      const double h = 1e-6 * std::max(std::abs(theta[k]), scale[k]);
      t[k] += h;
      (*this)(t, f1);
      J.col(k) = (f1 - f0) / h;
    }
    return 0;
  }
  const std::function<AugmentedModel(const VectorXd&)>& build;
  const FitContext& ctx;
  VectorXd scale, sigma;
};

/// The model's additive output terms (bias, drift, sinusoids) over the estimation record, samples × outputs.
MatrixXd additive_terms(const AugmentedModel& m, const FitContext& c) {
  MatrixXd a = MatrixXd::Zero(c.y.rows(), c.y.cols());
  for (Index i = 0; i < a.cols(); ++i) {
    const OutputStage& s = m.outputs[static_cast<size_t>(i)];
    for (Index k = 0; k < a.rows(); ++k) {
      const double t = static_cast<double>(c.first_sample + k) * c.Ts;
      double v = s.bias + s.drift * t;
      for (const Sinusoid& w : s.sinusoids)
        v += w.cosine * std::cos(2 * M_PI * w.frequency_hz * t) + w.sine * std::sin(2 * M_PI * w.frequency_hz * t);
      a(k, i) = v;
    }
  }
  return a;
}

/// The signal entering output i's static stage (the core output after its lag), over the estimation record.
VectorXd static_stage_input(const AugmentedModel& m, const FitContext& c, int i) {
  AugmentedModel bare = m;
  for (OutputStage& s : bare.outputs) {
    const double lag = s.lag_pole, width = s.play;  // the stages before the polynomial stay
    s = OutputStage{};
    s.lag_pole = lag, s.play = width;
  }
  return simulate(bare, c.u, c.first_sample, c.y).col(i);
}


// ---------------------------------------------------------------------------------------------------------
/// Plausible when some output's z-score (the member `z` of its signature) passes the threshold.
Evidence z_evidence(const ResidualSignature& s, double OutputSignature::*z, const std::string& what) {
  Evidence e;
  for (const OutputSignature& o : s.outputs) {
    e.plausible = e.plausible || std::abs(o.*z) > s.significance_z;
    e.findings.push_back(finding(what + " of the residual of " + o.output + " (z)", o.*z, s.significance_z));
  }
  return e;
}

/// Per output, the least squares of the residual on time functions (columns of X over the estimation record).
std::vector<VectorXd> residual_fit(const FitContext& c, const MatrixXd& X) {
  const MatrixXd r = c.y - simulate(c.model, c.u, c.first_sample, c.y);
  std::vector<VectorXd> th;
  for (Index i = 0; i < r.cols(); ++i) th.push_back(least_squares(X, r.col(i), c.skip));
  return th;
}

/// A bias b, or with `drift` b + s t (t the data set's time in seconds), added to each output in turn.
class OutputTrend : public Effect {
 public:
  explicit OutputTrend(bool drift) : drift_(drift) {}
  std::string name() const override { return drift_ ? "drift" : "bias"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    return drift_ ? z_evidence(s, &OutputSignature::trend_z, "linear trend") : z_evidence(s, &OutputSignature::mean_z, "mean");
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    MatrixXd X(c.y.rows(), drift_ ? 2 : 1);
    for (Index k = 0; k < X.rows(); ++k) {
      X(k, 0) = 1;
      if (drift_) X(k, 1) = static_cast<double>(c.first_sample + k) * c.Ts;
    }
    const std::vector<VectorXd> th = residual_fit(c, X);
    std::vector<EffectFit> fits;
    for (int i = 0; i < c.model.num_outputs(); ++i) {
      const VectorXd& t = th[static_cast<size_t>(i)];
      EffectFit f{c.model, {}, static_cast<int>(X.cols()), "output " + output_name(c, i)};
      OutputStage& s = f.model.outputs[static_cast<size_t>(i)];
      s.bias += t[0];
      f.params = {{"output", output_name(c, i)}, {drift_ ? "offset" : "bias", t[0]}};
      if (drift_) s.drift += t[1], f.params["drift_per_second"] = t[1];
      fits.push_back(f);
    }
    return fits;
  }

 private:
  bool drift_;
};

class PeriodicDisturbance : public Effect {
 public:
  std::string name() const override { return "periodic_disturbance"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    for (const OutputSignature& o : s.outputs)
      for (const SpectralPeak& p : o.peaks) {
        std::string t = "spectral peak of " + o.output + " at " + num(p.frequency_hz) + " Hz, " + num(10 * std::log10(p.ratio)) +
                        " dB over its background, coherence with the inputs " + num(p.coherence);
        t += p.input_coherent ? " (input-coherent: not a disturbance)" : " (not input-coherent)";
        e.findings.push_back(t);
        e.plausible = e.plausible || !p.input_coherent;
      }
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    const MatrixXd r = c.y - simulate(c.model, c.u, c.first_sample, c.y);
    for (int i = 0; i < c.model.num_outputs(); ++i)
      for (const SpectralPeak& p : output_of(c.signature, i).peaks) {
        if (p.input_coherent) continue;
        fits.push_back(at_frequency(c, r, i, p.frequency_hz));
        break;  // the strongest; the next round takes the next one
      }
    return fits;
  }

 private:
  static EffectFit at_frequency(const FitContext& c, const MatrixXd& r, int i, double f0) {
    const Index N = r.rows();
    MatrixXd X(N, 2);
    for (Index k = 0; k < N; ++k) {
      const double t = static_cast<double>(c.first_sample + k) * c.Ts;
      X(k, 0) = std::cos(2 * M_PI * f0 * t), X(k, 1) = std::sin(2 * M_PI * f0 * t);
    }
    const VectorXd ab = least_squares(X, r.col(i), c.skip);
    // The peak's frequency is known to a fraction of a PSD bin; over the record the phase drift of that
    // error is large, so the frequency is refined with the amplitudes on the simulation error.
    const auto build = [&c, i](const VectorXd& th) {
      AugmentedModel m = c.model;
      m.outputs[static_cast<size_t>(i)].sinusoids.push_back({th[0], th[1], th[2]});
      return m;
    };
    const double amp = std::max(ab.norm(), 1e-12), record_hz = 1.0 / (static_cast<double>(N) * c.Ts);
    const VectorXd th = fit_by_simulation(build, Eigen::Vector3d(f0, ab[0], ab[1]), Eigen::Vector3d(record_hz, amp, amp), c);
    EffectFit f{build(th), {}, 3, "output " + output_name(c, i)};
    f.params = {{"output", output_name(c, i)}, {"frequency_hz", th[0]}, {"amplitude", std::hypot(th[1], th[2])},
                {"phase_rad", std::atan2(-th[2], th[1])}};
    return f;
  }
};


class Delay : public Effect {
 public:
  std::string name() const override { return "delay"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    any_input_correlation(s, e);
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    for (int j = 0; j < c.model.num_inputs(); ++j) {
      // Integer delays 1 … D on the simulation error (a cost with one minimum per sample: a grid, not LM).
      const int D = max_delay(c, j);
      int best = 0;
      double best_cost = simulation_cost(c.model, c);
      for (int d = 1; d <= D; ++d) {
        AugmentedModel m = c.model;
        m.inputs[static_cast<size_t>(j)].delay += d;
        const double cost = simulation_cost(m, c);
        if (cost < best_cost) best_cost = cost, best = d;
      }
      if (best == 0) continue;
      EffectFit f{c.model, {}, 1, "input " + input_name(c, j)};
      f.model.inputs[static_cast<size_t>(j)].delay += best;
      f.params = {{"input", input_name(c, j)}, {"samples", f.model.inputs[static_cast<size_t>(j)].delay},
                  {"seconds", f.model.inputs[static_cast<size_t>(j)].delay * c.Ts}};
      fits.push_back(f);
    }
    return fits;
  }

 private:
  /// The largest positive cross-correlation lag found for the input (at least 5, at most 100 samples).
  static int max_delay(const FitContext& c, int j) {
    int lag = 5;
    for (const OutputSignature& o : c.signature.outputs) lag = std::max(lag, o.inputs[static_cast<size_t>(j)].lag + 3);
    return std::min(lag, 100);
  }
};

class ExtraPole : public Effect {
 public:
  std::string name() const override { return "extra_pole"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    any_input_correlation(s, e);
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    for (int i = 0; i < c.model.num_outputs(); ++i) {
      if (c.model.outputs[static_cast<size_t>(i)].lag_pole != 0) continue;
      // θ = log(τ/Ts), a = exp(−Ts/τ): every τ > 0 is a stable pole. Start from the best of a decade grid.
      // τ within [Ts/10, record/10]: a slower lag only flattens the output, which is not a pole but a failure.
      const double hi = std::log(static_cast<double>(c.y.rows()) / 10);
      const auto build = [&c, i, hi](const VectorXd& th) {
        AugmentedModel m = c.model;
        m.outputs[static_cast<size_t>(i)].lag_pole = std::exp(-std::exp(-std::clamp(th[0], std::log(0.1), hi)));
        return m;
      };
      double best = 0, best_cost = simulation_cost(c.model, c);
      for (double lt : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}) {
        const double cost = simulation_cost(build(VectorXd::Constant(1, lt)), c);
        if (cost < best_cost) best_cost = cost, best = lt;
      }
      const VectorXd th = fit_by_simulation(build, VectorXd::Constant(1, best), VectorXd::Constant(1, 1.0), c);
      EffectFit f{build(th), {}, 1, "output " + output_name(c, i)};
      const double tau = std::exp(std::clamp(th[0], std::log(0.1), hi)) * c.Ts;
      f.params = {{"output", output_name(c, i)}, {"time_constant_s", tau}, {"corner_hz", 1 / (2 * M_PI * tau)}};
      fits.push_back(f);
    }
    return fits;
  }
};

bool static_evidence(const ResidualSignature& s, const std::vector<std::string>& functions, Evidence& e, int sign = 0) {
  for (const OutputSignature& o : s.outputs)
    for (const StaticCorrelation& sc : o.static_functions) {
      if (std::find(functions.begin(), functions.end(), sc.function) == functions.end()) continue;
      e.findings.push_back(finding("correlation of the residual of " + o.output + " with " + sc.function + " of " + sc.signal +
                                       " (beyond ŷ)",
                                   sc.correlation, sc.band));
      e.plausible = e.plausible || (sc.significant && sign * sc.correlation >= 0);
    }
  return e.plausible;
}

class StaticOutputNonlinearity : public Effect {
 public:
  std::string name() const override { return "static_output_nonlinearity"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    static_evidence(s, {"y^2", "y^3", "|y|y"}, e);
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    const MatrixXd add = additive_terms(c.model, c);
    for (int i = 0; i < c.model.num_outputs(); ++i) {
      const OutputStage& s = c.model.outputs[static_cast<size_t>(i)];
      if (s.polynomial.size() > 0 || s.clip.active()) continue;
      // y = c₁ v + c₂ v² + c₃ v³ of the static stage's input v: linear in c, solved by least squares (Wiener).
      const VectorXd v = static_stage_input(c.model, c, i);
      MatrixXd X(v.size(), 3);
      X << v, v.array().square().matrix(), v.array().cube().matrix();
      const VectorXd coef = least_squares(X, c.y.col(i) - add.col(i), c.skip);
      EffectFit f{c.model, {}, 3, "output " + output_name(c, i)};
      f.model.outputs[static_cast<size_t>(i)].polynomial = coef;
      f.params = {{"output", output_name(c, i)}, {"form", "y = c1 v + c2 v^2 + c3 v^3, v the linear model's output"},
                  {"c1", coef[0]}, {"c2", coef[1]}, {"c3", coef[2]}};
      fits.push_back(f);
    }
    return fits;
  }
};

class StaticInputNonlinearity : public Effect {
 public:
  std::string name() const override { return "static_input_nonlinearity"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    static_evidence(s, {"G u^2", "G u^3"}, e);
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    for (int j = 0; j < c.model.num_inputs(); ++j) {
      if (c.model.inputs[static_cast<size_t>(j)].polynomial.size() > 0) continue;
      // u_eff = u + a₂ u² + a₃ u³ (Hammerstein; the core keeps the linear gain). Start from the least squares
      // of the residual on the core's response to u², u³, then refine with every other stage in place.
      const auto build = [&c, j](const VectorXd& th) {
        AugmentedModel m = c.model;
        m.inputs[static_cast<size_t>(j)].polynomial = Eigen::Vector3d(1.0, th[0], th[1]);
        return m;
      };
      const VectorXd start = hammerstein_start(c, j);
      const double su = std::max(spreads(c.u.col(j))[0], 1e-300);
      const VectorXd th = fit_by_simulation(build, start, Eigen::Vector2d(1 / su, 1 / (su * su)), c);
      EffectFit f{build(th), {}, 2, "input " + input_name(c, j)};
      f.params = {{"input", input_name(c, j)}, {"form", "u_eff = u + a2 u^2 + a3 u^3"}, {"a2", th[0]}, {"a3", th[1]}};
      fits.push_back(f);
    }
    return fits;
  }

 private:
  static VectorXd hammerstein_start(const FitContext& c, int j) {
    const MatrixXd r = c.y - simulate(c.model, c.u, c.first_sample, c.y);
    std::vector<int> outs(static_cast<size_t>(c.model.num_outputs()));
    for (size_t i = 0; i < outs.size(); ++i) outs[i] = static_cast<int>(i);
    const lti::StateSpace g = c.model.response_core().select(outs, {j});
    const Eigen::ArrayXd uj = c.u.col(j).array();
    const MatrixXd g2 = lti::lsim(g, uj.square().matrix()).y, g3 = lti::lsim(g, uj.cube().matrix()).y;
    MatrixXd X(r.size(), 2);
    X << Eigen::Map<const VectorXd>(g2.data(), g2.size()), Eigen::Map<const VectorXd>(g3.data(), g3.size());
    const Eigen::Map<const VectorXd> rv(r.data(), r.size());
    return X.colPivHouseholderQr().solve(rv);  // the start-up rows are few against N: not worth skipping here
  }
};

class NonlinearStiffness : public Effect {
 public:
  std::string name() const override { return "nonlinear_stiffness"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    static_evidence(s, {"y^3", "|y|y", "G y^3", "G |y|y"}, e);
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    for (int i = 0; i < c.model.num_outputs(); ++i)
      for (FeedbackFunction fn : {FeedbackFunction::Cube, FeedbackFunction::SignedSquare}) {
        if (c.refit_core) {
          fits.push_back(refitted(c, i, fn));
        } else {
          for (int j = 0; j < c.model.num_inputs(); ++j) fits.push_back(through_input(c, i, j, fn));
        }
      }
    return fits;
  }

 private:
  /// The restoring force k ψ(y − y₀) enters where input j does (a force on a given model): an extra core
  /// column −k B_j; k from the least squares of the residual on the core's response to ψ(measured y − ȳ),
  /// then k and the centre y₀ refined on the simulation error.
  static EffectFit through_input(const FitContext& c, int i, int j, FeedbackFunction fn) {
    const double mean = c.y.col(i).mean(), sy = spreads(c.y.col(i))[0];
    const lti::StateSpace g = c.model.response_core();
    const auto build = [&c, i, j, fn](const VectorXd& th) {
      AugmentedModel m = c.model;
      m.core = with_column(m.core, -th[0] * m.core.B().col(j));
      m.feedback.push_back({i, fn, th[1]});
      return m;
    };
    const MatrixXd r = c.y - simulate(c.model, c.u, c.first_sample, c.y);
    VectorXd psi(c.y.rows());
    for (Index k = 0; k < psi.size(); ++k) psi[k] = evaluate(fn, c.y(k, i) - mean);
    std::vector<int> outs(static_cast<size_t>(g.num_outputs()));
    for (size_t o = 0; o < outs.size(); ++o) outs[o] = static_cast<int>(o);
    const MatrixXd gp = lti::lsim(g.select(outs, {j}), psi).y;
    const double k0 = -gp.col(i).dot(r.col(i)) / std::max(gp.col(i).squaredNorm(), 1e-300);
    const VectorXd th = fit_by_simulation(build, Eigen::Vector2d(k0, mean), Eigen::Vector2d(std::max(std::abs(k0), 1e-300), sy), c);
    EffectFit f{build(th), {}, 2, "output " + output_name(c, i) + " → input " + input_name(c, j)};
    f.params = {{"output", output_name(c, i)}, {"input", input_name(c, j)}, {"function", to_string(fn)}, {"offset", th[1]},
                {"coefficient", th[0]}, {"form", "u_eff = u - k psi(y - y0)"}};
    return f;
  }

  /// ½(y[k] + y[k+1]) of the measured output: where simulate() evaluates the force (y[k] at the last sample).
  static double mid_interval(const MatrixXd& y, Index k, int i) {
    return k + 1 < y.rows() ? 0.5 * (y(k, i) + y(k + 1, i)) : y(k, i);
  }

  /// A core of our own is re-estimated with ψ(measured y − ȳ) at mid-interval as one more input (equation
  /// error: the spring force the data show); then the feedback column's scale is refined on the simulation
  /// error.
  static EffectFit refitted(const FitContext& c, int i, FeedbackFunction fn) {
    const double mean = c.y.col(i).mean();
    MatrixXd v = core_inputs(c);
    v.conservativeResize(Eigen::NoChange, v.cols() + 1);
    for (Index k = 0; k < v.rows(); ++k) v(k, v.cols() - 1) = evaluate(fn, mid_interval(c.y, k, i) - mean);
    // ψ(y) of a 50 mV output is ~1e-4 V³ beside inputs of ~0.1 V: scaled to the first input's spread for the
    // estimator, and its column scaled back.
    const double s = spreads(v.leftCols(1))[0] / spreads(v.rightCols(1))[0];
    v.rightCols(1) *= s;
    const lti::StateSpace fitted = c.refit_core(v);
    MatrixXd D = fitted.D();
    D.rightCols(1).setZero();
    std::vector<lti::Signal> names = c.model.core.inputs();
    names.push_back({"feedback" + std::to_string(names.size() + 1), ""});
    const lti::StateSpace core = renamed(lti::StateSpace(fitted.A(), fitted.B(), fitted.C(), D, fitted.Ts()), names, c.model.core.outputs());
    const VectorXd bw = s * core.B().rightCols(1);
    // The centre stays at the mean the core was re-estimated around: moved alone it trades against the core's
    // own offsets and finds local minima (Silverbox: 29 mV off-centre, a worse fit).
    // The re-estimated core explains all of y from these inputs: a parallel path already in is part of it now.
    const auto build = [&c, &core, &bw, i, fn, mean](const VectorXd& th) {
      AugmentedModel m = c.model;
      m.paths.clear();
      MatrixXd B = core.B();
      B.rightCols(1) = th[0] * bw;
      m.core = renamed(lti::StateSpace(core.A(), B, core.C(), core.D(), core.Ts()), core.inputs(), core.outputs());
      m.feedback.push_back({i, fn, mean});
      return m;
    };
    const VectorXd th = fit_by_simulation(build, VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 1.0), c);
    EffectFit f{build(th), {}, 1 + static_cast<int>(core.num_states()), "output " + output_name(c, i)};
    // In the units of the first input: k = −(DC gain from ψ)/(DC gain from u₁) at output i — the physical
    // coefficient when the core has the plant's order, a DC equivalent otherwise.
    const Eigen::MatrixXcd g1 = lti::TransferMatrixEvaluator(f.model.core).at_frequency(0.0);
    const double k = std::abs(g1(i, 0)) > 0 ? -(g1(i, g1.cols() - 1) / g1(i, 0)).real() : 0.0;
    f.params = {{"output", output_name(c, i)}, {"function", to_string(fn)}, {"offset", mean}, {"coefficient", k},
                {"form", "u1_eff = u1 - k psi(y - y0), the linear model re-estimated with it"}};
    return f;
  }

  static lti::StateSpace renamed(lti::StateSpace g, const std::vector<lti::Signal>& in, const std::vector<lti::Signal>& out) {
    g.set_inputs(in);
    g.set_outputs(out);
    return g;
  }

  static lti::StateSpace with_column(const lti::StateSpace& g, const VectorXd& b) {
    MatrixXd B(g.B().rows(), g.B().cols() + 1), D(g.D().rows(), g.D().cols() + 1);
    B << g.B(), b;
    D << g.D(), VectorXd::Zero(g.D().rows());
    lti::StateSpace out(g.A(), B, g.C(), D, g.Ts());
    std::vector<lti::Signal> in = g.inputs();
    in.push_back({"feedback" + std::to_string(in.size() + 1), ""});
    out.set_inputs(in);
    out.set_outputs(g.outputs());
    return out;
  }

  /// The core's inputs over the estimation record as the current model forms them (the input stages
  /// applied; the current feedback signals from the measured output).
  static MatrixXd core_inputs(const FitContext& c) {
    const AugmentedModel& m = c.model;
    MatrixXd v(c.u.rows(), m.core.num_inputs());
    v.leftCols(m.num_inputs()) = input_stage_outputs(m, c.u);
    for (Index k = 0; k < v.rows(); ++k) {
      for (size_t f = 0; f < m.feedback.size(); ++f)
        v(k, m.num_inputs() + static_cast<Index>(f)) =
            evaluate(m.feedback[f].function, mid_interval(c.y, k, m.feedback[f].output) - m.feedback[f].offset);
    }
    return v;
  }
};

class Saturation : public Effect {
 public:
  std::string name() const override { return "saturation"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    static_evidence(s, {"y^3", "G u^3"}, e, -1);  // a clip compresses: the residual opposes the cube
    for (const OutputSignature& o : s.outputs)
      e.findings.push_back("gain of the larger half of the amplitudes of " + o.output + " over the smaller half " +
                           num(o.amplitude_gain_ratio));
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    for (int i = 0; i < c.model.num_outputs(); ++i) {
      if (c.model.outputs[static_cast<size_t>(i)].clip.active()) continue;
      // y = clip(g v) with the levels started at the measured extremes, which a clipped output reaches.
      const auto build = [&c, i](const VectorXd& th) {
        AugmentedModel m = c.model;
        OutputStage& s = m.outputs[static_cast<size_t>(i)];
        s.polynomial = VectorXd::Constant(1, th[0]);
        s.clip = {std::min(th[1], th[2]), std::max(th[1], th[2])};
        return m;
      };
      const MatrixXd add = additive_terms(c.model, c);
      const VectorXd y = c.y.col(i) - add.col(i);
      const double sy = spreads(y)[0];
      const VectorXd th = fit_by_simulation(build, Eigen::Vector3d(1.0, y.minCoeff(), y.maxCoeff()), Eigen::Vector3d(1.0, sy, sy), c);
      EffectFit f{build(th), {}, 3, "output " + output_name(c, i)};
      f.params = {{"at", "output"}, {"output", output_name(c, i)}, {"lower", std::min(th[1], th[2])},
                  {"upper", std::max(th[1], th[2])}, {"gain", th[0]}};
      fits.push_back(f);
    }
    for (int j = 0; j < c.model.num_inputs(); ++j) {
      if (c.model.inputs[static_cast<size_t>(j)].clip.active()) continue;
      const auto build = [&c, j](const VectorXd& th) {
        AugmentedModel m = c.model;
        m.inputs[static_cast<size_t>(j)].clip = {std::min(th[0], th[1]), std::max(th[0], th[1])};
        return m;
      };
      // An input clip's level is not in the data (the input is measured before it): the best of a grid of
      // quantiles of the input starts the search.
      const VectorXd uj = c.u.col(j);
      const double mid = uj.mean(), half = 0.5 * (uj.maxCoeff() - uj.minCoeff());
      double best = 1.0, best_cost = simulation_cost(c.model, c);
      for (double q : {0.3, 0.5, 0.7, 0.85}) {
        const double cost = simulation_cost(build(Eigen::Vector2d(mid - q * half, mid + q * half)), c);
        if (cost < best_cost) best_cost = cost, best = q;
      }
      if (best == 1.0) continue;
      const VectorXd th = fit_by_simulation(build, Eigen::Vector2d(mid - best * half, mid + best * half),
                                            Eigen::Vector2d(half, half), c);
      EffectFit f{build(th), {}, 2, "input " + input_name(c, j)};
      f.params = {{"at", "input"}, {"input", input_name(c, j)}, {"lower", std::min(th[0], th[1])}, {"upper", std::max(th[0], th[1])}};
      fits.push_back(f);
    }
    return fits;
  }
};

}  // namespace

double simulation_cost(const AugmentedModel& m, const FitContext& c) {
  try {
    const MatrixXd e = c.y - simulate(m, c.u, c.first_sample, c.y);
    const Index n = c.y.rows() - c.skip;
    const VectorXd s = spreads(c.y.bottomRows(n));
    double cost = 0;
    for (Index i = 0; i < e.cols(); ++i) cost += e.col(i).tail(n).squaredNorm() / (s[i] * s[i]);
    return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
  } catch (const NumericalFailure&) {
    return std::numeric_limits<double>::infinity();
  }
}

VectorXd fit_by_simulation(const std::function<AugmentedModel(const VectorXd&)>& build, const VectorXd& theta0,
                           const VectorXd& scale, const FitContext& c, int max_evaluations) {
  SimulationFunctor f(build, c, scale);
  Eigen::LevenbergMarquardt<SimulationFunctor> lm(f);
  lm.setMaxfev(max_evaluations);
  lm.setFtol(1e-10);
  lm.setXtol(1e-10);
  VectorXd theta = theta0;
  lm.minimize(theta);
  return simulation_cost(build(theta), c) < simulation_cost(build(theta0), c) ? theta : theta0;
}

std::vector<std::unique_ptr<Effect>> effect_library() {
  std::vector<std::unique_ptr<Effect>> l;
  l.push_back(std::make_unique<Delay>());
  l.push_back(std::make_unique<ExtraPole>());
  l.push_back(make_resonance());
  l.push_back(std::make_unique<PeriodicDisturbance>());
  l.push_back(std::make_unique<StaticOutputNonlinearity>());
  l.push_back(std::make_unique<StaticInputNonlinearity>());
  l.push_back(std::make_unique<NonlinearStiffness>());
  l.push_back(std::make_unique<Saturation>());
  l.push_back(make_hysteresis());
  l.push_back(std::make_unique<OutputTrend>(false));
  l.push_back(std::make_unique<OutputTrend>(true));
  l.push_back(make_cross_coupling());
  l.push_back(make_time_variation());
  return l;
}

std::vector<std::string> effect_names() {
  std::vector<std::string> n;
  for (const auto& e : effect_library()) n.push_back(e->name());
  return n;
}

}  // namespace ambstudio::discrepancy
