#pragma once
// The model the discrepancy analysis grows: an LTI core (discrete, at the data's Ts) with the effects the
// hypotheses add around it, in signal-flow order for every sample k —
//   input side    u_eff = sat(poly(play(u[k − d])))              delay, backlash, static input nonlinearity, saturation
//   feedback      w = ψ(½(y_lin[k] + y_lin[k+1]) − y₀)          nonlinear stiffness (e.g. a cubic spring)
//   core          x⁺ = A x + B [u_eff; w],  y_lin = C x + D [u_eff; 0] + Σₚ Pₚ(u_eff,jₚ)   paths: resonance, coupling
// (the feedback at mid-interval is implicit: simulate() solves it per sample; the parallel paths Pₚ are
// linear and run as extra core states, core_with_paths).
//   output side   y = (1 + g·t)·sat(poly(play(lag(y_lin)))) + bias + drift·t + Σ aᵢ cos ωᵢt + bᵢ sin ωᵢt
//   prediction    x⁺ += K (y_measured[k] − y[k])                 only for an unstable core (K non-empty)
// An augmentation with nothing set is the core alone. Every field is a plain value with its identity as
// default, so that an effect is one change of this struct (effect.hpp).
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>
#include <vector>
#include "lti/state_space.hpp"

namespace ambstudio::discrepancy {

/// A static odd/even function of a signal fed back into the core through an extra core input (the
/// spring force of a cubic stiffness k₃ (y − y₀)³, or |y − y₀|(y − y₀) for a quadratic one).
enum class FeedbackFunction { Cube, SignedSquare };
const char* to_string(FeedbackFunction f);
double evaluate(FeedbackFunction f, double v);

struct Feedback {
  int output = 0;      ///< the core output whose value drives it
  FeedbackFunction function = FeedbackFunction::Cube;
  double offset = 0;   ///< y₀: the equilibrium the spring is centred on
};

/// y = Σₖ cₖ xᵏ (k = 1 … K); empty = identity. Also used for inputs.
using Polynomial = Eigen::VectorXd;
double evaluate(const Polynomial& p, double x);

/// A hard clip to [lower, upper] (±∞ = none).
struct Clip {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool active() const { return std::isfinite(lower) || std::isfinite(upper); }
};

/// One additive sinusoid a cos(2πft) + b sin(2πft), t in seconds from the record's first sample.
struct Sinusoid {
  double frequency_hz = 0, cosine = 0, sine = 0;
};

/// The play (backlash) operator of width w: its output o stays put while the input moves within ±w/2 of it
/// and is dragged along beyond, o[k] = min(max(o[k−1], x[k] − w/2), x[k] + w/2), o[0] = x[0]. w = 0 is the
/// identity. The direction of motion decides the output (o = x ∓ w/2 while x rises/falls): hysteresis.
double play(double previous, double x, double width);

struct InputStage {
  int delay = 0;        ///< samples
  Polynomial polynomial;
  Clip clip;
  double play = 0;      ///< backlash width, input units; 0 = none
};

struct OutputStage {
  double lag_pole = 0;  ///< first-order lag y_f[k] = a y_f[k−1] + (1 − a) y[k] (unit DC gain); 0 = none
  Polynomial polynomial;
  Clip clip;
  double bias = 0;
  double drift = 0;     ///< per second
  std::vector<Sinusoid> sinusoids;
  double play = 0;      ///< hysteresis width of the output (play of the lagged output), output units; 0 = none
  double gain_rate = 0; ///< g of a slowly varying gain 1 + g·t (t in seconds of the data set), per second
};

/// A linear SISO path from the data's input `input` (after its input stage) to the core's output `output`,
/// in parallel with the core: an unmodelled resonance, or a coupling the core lacks.
struct ParallelPath {
  int input = 0, output = 0;
  lti::StateSpace path = lti::StateSpace::gain(Eigen::MatrixXd::Zero(1, 1), 1.0);  ///< discrete, the core's Ts
};

struct AugmentedModel {
  /// Discrete; its inputs are the data's inputs, then one per feedback channel (in `feedback` order). The
  /// feedback columns of D must be zero (the loop would be algebraic).
  lti::StateSpace core = lti::StateSpace::gain(Eigen::MatrixXd::Zero(1, 1), 1.0);
  std::vector<InputStage> inputs;
  std::vector<Feedback> feedback;
  std::vector<OutputStage> outputs;
  std::vector<ParallelPath> paths;  ///< summed into y_lin, before the output stages
  /// Empty: the model is simulated. States × outputs: the core is unstable and the model predicts one step
  /// ahead instead, its state corrected by the innovation of the whole model's output (prediction_gain).
  Eigen::MatrixXd correction;

  /// A core with identity stages (its inputs and outputs are the data's).
  static AugmentedModel of(const lti::StateSpace& core);
  int num_inputs() const { return static_cast<int>(inputs.size()); }
  int num_outputs() const { return static_cast<int>(outputs.size()); }
  bool predicts() const { return correction.size() > 0; }
  /// The system through which a signal added to the core's inputs reaches its outputs: the core with its
  /// parallel paths (core_with_paths), or for a predicting model its predictor (A − K C, B − K D, C, D), since
  /// the correction feeds part of it back.
  lti::StateSpace response_core() const;
};

/// The steady-state Kalman gain that corrects only the unstable modes of a core: process noise Q = 0 and
/// measurement noise R = diag(σᵢ²) of the measured outputs. Its predictor A − K C has the unstable poles λ
/// mirrored to 1/λ̄ and keeps the stable ones (Anderson & Moore, Optimal Filtering, 4.4), so that what can be
/// simulated still is, and the residual of a correct model is its innovation (white). NumericalFailure for a
/// core whose unstable modes the outputs do not see, or with a mode on the unit circle.
Eigen::MatrixXd prediction_gain(const lti::StateSpace& core, const Eigen::VectorXd& output_spread);

/// The model's response to u (samples × inputs) from the state `x0` of core_with_paths (empty = 0), the record starting at
/// sample `first_sample` of the data set (drift and sinusoids are functions of that absolute time; delayed
/// inputs before the record's start are its first sample). A predicting model needs the `measured` outputs
/// (samples × outputs) and returns its one-step predictions. Throws NumericalFailure for a response that
/// becomes non-finite, InvalidInput for a predicting model without measured outputs of the record's length.
Eigen::MatrixXd simulate(const AugmentedModel& m, const Eigen::MatrixXd& u, Eigen::Index first_sample = 0,
                         const Eigen::MatrixXd& measured = Eigen::MatrixXd(), const Eigen::VectorXd& x0 = Eigen::VectorXd());

/// The initial state (of core_with_paths) that best explains the first `horizon` samples of y (as MATLAB's compare
/// estimates it, instead of discarding a start-up): Gauss–Newton on the normalised output error, the
/// Jacobian by finite differences of simulate() from x0 = 0 (exact for a linear model, whose response is
/// affine in x0), two steps. Zero when that does not lower the error over the horizon.
Eigen::VectorXd estimate_initial_state(const AugmentedModel& m, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                                       Eigen::Index first_sample, Eigen::Index horizon);

/// Samples until the slowest mode of the model's state (its predictor's, if it predicts) has decayed to 1 %
/// (the start-up of x = 0 that scoring skips), at most `cap`. An unstable one gives `cap`.
Eigen::Index transient_samples(const AugmentedModel& m, Eigen::Index cap);

/// The core's data inputs after the input stages, u_eff (samples × inputs), for the record u.
Eigen::MatrixXd input_stage_outputs(const AugmentedModel& m, const Eigen::MatrixXd& u);

/// The core with the parallel paths appended as states (A block-diagonal, each path's B in its input's
/// column, its C and D added to its output's row): one LTI system that is y_lin. The core itself without paths.
lti::StateSpace core_with_paths(const AugmentedModel& m);

}  // namespace ambstudio::discrepancy
