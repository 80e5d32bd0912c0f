// The effects of dynamics, memory and time (effect.hpp; DESIGN.md's resonance, hysteresis, cross_coupling,
// time_variation): an unmodelled lightly damped mode and a missing coupling between channels are parallel
// linear paths (AugmentedModel::paths), backlash is a play operator at an input or output, a slowly varying
// gain is OutputStage::gain_rate. As in effects.cpp: linear parameters by least squares on the residual, the
// others from a grid start refined by fit_by_simulation.
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include "discrepancy/effect_support.hpp"
#include "lti/conversions.hpp"
#include "lti/simulate.hpp"

namespace ambstudio::discrepancy::support {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd residual(const FitContext& c) { return c.y - simulate(c.model, c.u, c.first_sample, c.y); }

/// The response of a SISO path to input j as the model's input stage delivers it (what a parallel path sees).
VectorXd path_response(const lti::StateSpace& path, const MatrixXd& u_eff, int j) {
  return lti::lsim(path, u_eff.col(j)).y.col(0);
}

/// The gain k of r ≈ k p by least squares over the scored rows, and the cost ‖r − k p‖² left.
std::pair<double, double> scaled_fit(const VectorXd& p, const VectorXd& r, Index skip) {
  const Index n = p.size() - skip;
  const double pp = p.tail(n).squaredNorm();
  const double k = pp > 0 ? p.tail(n).dot(r.tail(n)) / pp : 0.0;
  return {k, (r.tail(n) - k * p.tail(n)).squaredNorm()};
}

AugmentedModel with_path(const AugmentedModel& m, int j, int i, const lti::StateSpace& path) {
  AugmentedModel out = m;
  out.paths.push_back({j, i, path});
  return out;
}

/// Whether the model's output is its linear output unchanged plus additive terms (no feedback, identity output
/// stages but bias, drift, sinusoids, and no prediction correction feeding it back): then a path's response
/// adds to the output exactly as it adds to r.
bool paths_add_to_the_output(const AugmentedModel& m) {
  if (!m.feedback.empty() || m.predicts()) return false;
  return std::all_of(m.outputs.begin(), m.outputs.end(), [](const OutputStage& s) {
    return s.lag_pole == 0 && s.polynomial.size() == 0 && !s.clip.active() && s.play == 0 && s.gain_rate == 0;
  });
}

/// A parallel path's parameters θ (path(θ) from input j to output i): first by output error on the residual
/// alone — the path with the model's input stages and no core, simulated against r, a few states instead of the
/// whole model — then, when the model's stages or feedback act on the path too, a short fit_by_simulation of the
/// whole model from there. Both Levenberg–Marquardt; the first does the searching cheaply (on a 10⁵-sample record
/// with a nonlinear core the whole-model search alone took a third of the analysis' time).
VectorXd fit_path(const FitContext& c, const MatrixXd& r, int j, int i,
                  const std::function<lti::StateSpace(const VectorXd&)>& path, const VectorXd& theta0, const VectorXd& scale) {
  AugmentedModel bare = AugmentedModel::of(lti::StateSpace::gain(MatrixXd::Zero(c.model.num_outputs(), c.model.num_inputs()), c.Ts));
  bare.inputs = c.model.inputs;
  const FitContext on_residual{bare, c.u, r, c.first_sample, c.skip, c.Ts, c.signature, {}, c.cancel};
  const VectorXd th = fit_by_simulation([&](const VectorXd& t) { return with_path(bare, j, i, path(t)); }, theta0, scale, on_residual);
  if (paths_add_to_the_output(c.model)) return th;
  return fit_by_simulation([&](const VectorXd& t) { return with_path(c.model, j, i, path(t)); }, th, scale, c, 30);
}

std::string path_where(const FitContext& c, int j, int i) { return "input " + input_name(c, j) + " → output " + output_name(c, i); }

// ---------------------------------------------------------------------------------------------------------
/// A lightly damped mode in parallel: g ω²/(s² + 2ζω s + ω²) from input j to output i (unit-DC-gain shape times
/// g, ω = 2πf), ZOH-discretised like the data's inputs. ζ is kept in [0.001, 0.5] and a fit that ends at 0.5 is
/// dropped: a better-damped second-order path is not a resonance, and unbounded it imitates a lag
/// (cross_coupling's, extra_pole's; on the cubic-spring record it took 2 % of a model's error at ζ = 0.5).
class Resonance : public Effect {
 public:
  std::string name() const override { return "resonance"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    for (const OutputSignature& o : s.outputs)
      for (const SpectralPeak& p : o.peaks) {
        if (!p.input_coherent) continue;
        e.findings.push_back("input-coherent spectral peak of " + o.output + " at " + num(p.frequency_hz) + " Hz, " +
                             num(10 * std::log10(p.ratio)) + " dB over its background, coherence with the inputs " + num(p.coherence) +
                             " (input-coherent)");
        e.plausible = true;
      }
    if (!e.plausible) e.findings.push_back("no input-coherent spectral peak");
    any_input_correlation(s, e);
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    const MatrixXd r = residual(c), u_eff = input_stage_outputs(c.model, c.u);
    for (int i = 0; i < c.model.num_outputs(); ++i) {
      const double f0 = start_frequency(output_signature_of(c, i), c.Ts);
      if (!(f0 > 0)) continue;
      for (int j = 0; j < c.model.num_inputs(); ++j)
        if (std::optional<EffectFit> f = fitted(c, r, u_eff, i, j, f0)) fits.push_back(std::move(*f));
    }
    return fits;
  }

 private:
  static const OutputSignature& output_signature_of(const FitContext& c, int i) { return c.signature.outputs[static_cast<size_t>(i)]; }

  static double zeta_of(double theta) { return std::clamp(std::exp(theta), 1e-3, 0.5); }

  static lti::StateSpace path(double f, double zeta, double gain, double Ts) {
    const double w = 2 * M_PI * std::clamp(f, 1e-6 / Ts, 0.45 / Ts);
    Eigen::Matrix2d A;
    A << 0, 1, -w * w, -2 * zeta * w;
    return lti::c2d(lti::StateSpace(A, Eigen::Vector2d(0, gain * w * w), Eigen::RowVector2d(1, 0), MatrixXd::Zero(1, 1)), Ts);
  }

  /// The strongest input-coherent peak of the residual; without one, the residual PSD's largest bin above DC
  /// (the cross-correlation alone made the effect plausible).
  static double start_frequency(const OutputSignature& o, double Ts) {
    for (const SpectralPeak& p : o.peaks)
      if (p.input_coherent) return p.frequency_hz;
    if (o.psd.size() < 3) return 0;
    Index at = 0;
    o.psd.tail(o.psd.size() - 1).maxCoeff(&at);
    return std::min(o.psd_frequencies_hz[at + 1], 0.45 / Ts);
  }

  static std::optional<EffectFit> fitted(const FitContext& c, const MatrixXd& r, const MatrixXd& u_eff, int i, int j, double f0) {
    // ζ from a grid, the gain by least squares of the residual on the unit-gain path's response; then all
    // three on the simulation error (the peak frequency is known to a PSD bin, ζ not at all).
    double best_cost = std::numeric_limits<double>::infinity(), zeta = 0.05, gain = 0;
    for (double z : {0.01, 0.03, 0.1, 0.3}) {
      const auto [k, cost] = scaled_fit(path_response(path(f0, z, 1.0, c.Ts), u_eff, j), r.col(i), c.skip);
      if (cost < best_cost) best_cost = cost, zeta = z, gain = k;
    }
    const auto make = [&c](const VectorXd& th) { return path(th[0], zeta_of(th[1]), th[2], c.Ts); };
    const VectorXd th = fit_path(c, r, j, i, make, Eigen::Vector3d(f0, std::log(zeta), gain),
                                 Eigen::Vector3d(f0, 1.0, std::max(std::abs(gain), 1e-12)));
    const double z = zeta_of(th[1]);
    if (z >= 0.5 * (1 - 1e-9)) return std::nullopt;  // at the bound: a damped path, not a resonance
    EffectFit f{with_path(c.model, j, i, make(th)), {}, 3, path_where(c, j, i)};
    f.params = {{"input", input_name(c, j)}, {"output", output_name(c, i)}, {"frequency_hz", th[0]},
                {"damping_ratio", z}, {"gain", th[2]}, {"peak_gain", th[2] / (2 * z * std::sqrt(1 - z * z))},
                {"form", "y += gain w^2/(s^2 + 2 zeta w s + w^2) u, w = 2 pi f"}};
    return f;
  }
};

// ---------------------------------------------------------------------------------------------------------
/// A missing low-order path from input j to output i of a MIMO model (a channel the core couples too weakly or
/// not at all): first order k(1 − a) z⁻¹/(1 − a z⁻¹) (DC gain k, pole a) or second order (b₁z⁻¹ + b₂z⁻²)/(1 − a₁z⁻¹
/// − a₂z⁻²); the order by the Bayesian criterion on the estimation error (a second order fits noise a little
/// better than a true first order, and the selection compares the best variant's gain only).
class CrossCoupling : public Effect {
 public:
  std::string name() const override { return "cross_coupling"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel& m) const override {
    Evidence e;
    if (m.num_inputs() < 2 && m.num_outputs() < 2) {
      e.findings.push_back("the model has one input and one output: there is no other channel to couple");
      return e;
    }
    any_input_correlation(s, e);
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    if (c.model.num_inputs() < 2 && c.model.num_outputs() < 2) return fits;
    const MatrixXd r = residual(c), u_eff = input_stage_outputs(c.model, c.u);
    for (int i = 0; i < c.model.num_outputs(); ++i)
      for (int j = 0; j < c.model.num_inputs(); ++j)
        if (c.signature.outputs[static_cast<size_t>(i)].inputs[static_cast<size_t>(j)].significant)
          fits.push_back(fitted(c, r, u_eff, i, j));
    return fits;
  }

 private:
  static lti::StateSpace first_order(double a, double k, double Ts) {
    return lti::StateSpace(MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, k * (1 - a)), MatrixXd::Ones(1, 1),
                           MatrixXd::Zero(1, 1), Ts);
  }
  /// Observer form of (b₁z⁻¹ + b₂z⁻²)/(1 − a₁z⁻¹ − a₂z⁻²): x₁⁺ = a₁x₁ + x₂ + b₁u, x₂⁺ = a₂x₁ + b₂u, y = x₁.
  static lti::StateSpace second_order(const VectorXd& th, double Ts) {
    Eigen::Matrix2d A;
    A << th[0], 1, th[1], 0;
    return lti::StateSpace(A, Eigen::Vector2d(th[2], th[3]), Eigen::RowVector2d(1, 0), MatrixXd::Zero(1, 1), Ts);
  }

  static EffectFit fitted(const FitContext& c, const MatrixXd& r, const MatrixXd& u_eff, int i, int j) {
    EffectFit one = first(c, r, u_eff, i, j);
    const std::optional<EffectFit> two = second(c, r, u_eff, i, j);
    if (!two) return one;
    const double n = static_cast<double>((c.y.rows() - c.skip) * c.y.cols());
    const auto bic = [&c, n](const EffectFit& f) { return n * std::log(std::max(simulation_cost(f.model, c), 1e-300)) + f.parameters * std::log(n); };
    return bic(*two) < bic(one) ? *two : one;
  }

  /// Pole a = tanh θ₀ (stable for every θ) from a grid, the DC gain by least squares, then LM on both.
  static EffectFit first(const FitContext& c, const MatrixXd& r, const MatrixXd& u_eff, int i, int j) {
    double best_cost = std::numeric_limits<double>::infinity(), a0 = 0.5, k0 = 0;
    for (double a : {0.0, 0.5, 0.8, 0.9, 0.95, 0.98, 0.99}) {
      const auto [k, cost] = scaled_fit(path_response(first_order(a, 1.0, c.Ts), u_eff, j), r.col(i), c.skip);
      if (cost < best_cost) best_cost = cost, a0 = a, k0 = k;
    }
    const auto make = [&c](const VectorXd& th) { return first_order(std::tanh(th[0]), th[1], c.Ts); };
    const VectorXd th = fit_path(c, r, j, i, make, Eigen::Vector2d(std::atanh(a0), k0), Eigen::Vector2d(1.0, std::max(std::abs(k0), 1e-12)));
    const double a = std::tanh(th[0]);
    EffectFit f{with_path(c.model, j, i, make(th)), {}, 2, path_where(c, j, i)};
    f.params = {{"input", input_name(c, j)}, {"output", output_name(c, i)}, {"order", 1}, {"dc_gain", th[1]}, {"pole", a},
                {"form", "y_i += k (1 - a) z^-1 / (1 - a z^-1) u_j"}};
    if (a > 0) f.params["time_constant_s"] = -c.Ts / std::log(a);
    return f;
  }

  /// ARX(2, 2) of the residual on u_j (equation error: a start, biased by the noise), then LM on the
  /// simulation error; none when the ARX poles are unstable.
  static std::optional<EffectFit> second(const FitContext& c, const MatrixXd& r, const MatrixXd& u_eff, int i, int j) {
    const Index N = r.rows();
    MatrixXd X = MatrixXd::Zero(N, 4);
    for (Index k = 2; k < N; ++k) X.row(k) << r(k - 1, i), r(k - 2, i), u_eff(k - 1, j), u_eff(k - 2, j);
    const VectorXd th0 = least_squares(X, r.col(i), std::max<Index>(c.skip, 2));
    // z² − a₁z − a₂ = 0: both roots inside the unit circle.
    const std::complex<double> d = std::sqrt(std::complex<double>(th0[0] * th0[0] + 4 * th0[1], 0));
    if (std::max(std::abs(0.5 * (th0[0] + d)), std::abs(0.5 * (th0[0] - d))) >= 1) return std::nullopt;
    const auto make = [&c](const VectorXd& th) { return second_order(th, c.Ts); };
    const double sb = std::max(th0.tail(2).cwiseAbs().maxCoeff(), 1e-12);
    const VectorXd th = fit_path(c, r, j, i, make, th0, Eigen::Vector4d(1.0, 1.0, sb, sb));
    EffectFit f{with_path(c.model, j, i, make(th)), {}, 4, path_where(c, j, i)};
    const double den = 1 - th[0] - th[1];
    f.params = {{"input", input_name(c, j)}, {"output", output_name(c, i)}, {"order", 2},
                {"dc_gain", den != 0 ? (th[2] + th[3]) / den : std::numeric_limits<double>::infinity()},
                {"a1", th[0]}, {"a2", th[1]}, {"b1", th[2]}, {"b2", th[3]},
                {"form", "y_i += (b1 z^-1 + b2 z^-2) / (1 - a1 z^-1 - a2 z^-2) u_j"}};
    return f;
  }
};

// ---------------------------------------------------------------------------------------------------------
/// Backlash (play of width w, augmented_model.hpp) at an input, or hysteresis of an output: the output then
/// depends on the direction of motion, which the signature's rising-minus-falling residual mean shows.
class Hysteresis : public Effect {
 public:
  std::string name() const override { return "hysteresis"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    for (const OutputSignature& o : s.outputs) {
      e.findings.push_back(finding("residual mean of " + o.output + " while ŷ rises minus while it falls (z)", o.direction_z,
                                   s.significance_z));
      e.plausible = e.plausible || std::abs(o.direction_z) > s.significance_z;
    }
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    std::vector<EffectFit> fits;
    for (int j = 0; j < c.model.num_inputs(); ++j)
      if (c.model.inputs[static_cast<size_t>(j)].play == 0)
        add(fits, c, [j](AugmentedModel& m) -> double& { return m.inputs[static_cast<size_t>(j)].play; },
            spreads(c.u.col(j))[0], "input", input_name(c, j));
    for (int i = 0; i < c.model.num_outputs(); ++i)
      if (c.model.outputs[static_cast<size_t>(i)].play == 0)
        add(fits, c, [i](AugmentedModel& m) -> double& { return m.outputs[static_cast<size_t>(i)].play; },
            spreads(c.y.col(i))[0], "output", output_name(c, i));
    return fits;
  }

 private:
  /// Width w = |θ| from a grid of fractions of the signal's spread (the simulation cost is not smooth at
  /// w = 0), then LM; no variant when no width of the grid helps.
  template <class Width>
  static void add(std::vector<EffectFit>& fits, const FitContext& c, Width width, double spread, const std::string& at,
                  const std::string& signal) {
    const auto build = [&c, &width](const VectorXd& th) {
      AugmentedModel m = c.model;
      width(m) = std::abs(th[0]);
      return m;
    };
    double best = 0, best_cost = simulation_cost(c.model, c);
    for (double q : {0.01, 0.03, 0.1, 0.2, 0.4, 0.8}) {
      const double cost = simulation_cost(build(VectorXd::Constant(1, q * spread)), c);
      if (cost < best_cost) best_cost = cost, best = q * spread;
    }
    if (best == 0) return;
    const VectorXd th = fit_by_simulation(build, VectorXd::Constant(1, best), VectorXd::Constant(1, spread), c);
    EffectFit f{build(th), {}, 1, at + " " + signal};
    f.params = {{"at", at}, {at, signal}, {"width", std::abs(th[0])},
                {"form", "play operator: the signal moves once it is more than width/2 from its held value"}};
    fits.push_back(f);
  }
};

// ---------------------------------------------------------------------------------------------------------
/// A slowly varying gain y = (1 + g t) y_model (t the data set's time in seconds, as drift's): the residual
/// is g t y_model, seen as its correlation with t ŷ beyond ŷ, or as a non-stationary run test.
class TimeVariation : public Effect {
 public:
  std::string name() const override { return "time_variation"; }
  Evidence evidence(const ResidualSignature& s, const AugmentedModel&) const override {
    Evidence e;
    for (const OutputSignature& o : s.outputs) {
      for (const StaticCorrelation& sc : o.static_functions) {
        if (sc.function != "t y") continue;
        e.findings.push_back(finding("correlation of the residual of " + o.output + " with t ŷ (beyond ŷ)", sc.correlation, sc.band));
        e.plausible = e.plausible || sc.significant;
      }
      if (!o.run_test_done) continue;
      const bool moving = o.run_test.verdict == stats::StationarityVerdict::NonStationary;
      e.findings.push_back("run test of the residual of " + o.output + ": " + std::to_string(o.run_test.votes_stationary) +
                           " of 4 moments stationary" + (moving ? " (non-stationary)" : ""));
      e.plausible = e.plausible || moving;
    }
    return e;
  }
  std::vector<EffectFit> fit(const FitContext& c) const override {
    // The output before the additive terms and the gain's variation, w; then the residual r = δg t w + noise
    // is linear in the change δg of the rate: least squares.
    AugmentedModel bare = c.model;
    for (OutputStage& s : bare.outputs) s.bias = 0, s.drift = 0, s.sinusoids.clear(), s.gain_rate = 0;
    const MatrixXd w = simulate(bare, c.u, c.first_sample, c.y), r = residual(c);
    std::vector<EffectFit> fits;
    for (int i = 0; i < c.model.num_outputs(); ++i) {
      VectorXd tw(w.rows());
      for (Index k = 0; k < tw.size(); ++k) tw[k] = static_cast<double>(c.first_sample + k) * c.Ts * w(k, i);
      const double dg = scaled_fit(tw, r.col(i), c.skip).first;
      EffectFit f{c.model, {}, 1, "output " + output_name(c, i)};
      f.model.outputs[static_cast<size_t>(i)].gain_rate += dg;
      f.params = {{"output", output_name(c, i)}, {"gain_rate_per_second", f.model.outputs[static_cast<size_t>(i)].gain_rate},
                  {"form", "y = (1 + g t) y_model, t in seconds from the data set's start"}};
      fits.push_back(f);
    }
    return fits;
  }
};

}  // namespace

std::unique_ptr<Effect> make_resonance() { return std::make_unique<Resonance>(); }
std::unique_ptr<Effect> make_hysteresis() { return std::make_unique<Hysteresis>(); }
std::unique_ptr<Effect> make_cross_coupling() { return std::make_unique<CrossCoupling>(); }
std::unique_ptr<Effect> make_time_variation() { return std::make_unique<TimeVariation>(); }

}  // namespace ambstudio::discrepancy::support
