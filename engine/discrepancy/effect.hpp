#pragma once
// A hypothesis about what the model lacks (issue 12, step 4): one class per effect, named by DESIGN.md's
// vocabulary. An effect reads the residual's signature to say whether it is plausible and why (Evidence,
// with the numbers), and fits its parameters on the estimation data as a change of the AugmentedModel —
// by least squares where the effect is linear in them, else by Levenberg–Marquardt on the simulation error
// (fit_by_simulation). The analysis (discrepancy_analysis.hpp) scores every fit on the validation data.
// A new effect is one class (effects.cpp, effects_dynamic.cpp) and one line in effect_library().
#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>
#include "discrepancy/augmented_model.hpp"
#include "discrepancy/residual_signature.hpp"
#include "jobs/cancellation.hpp"

namespace ambstudio::discrepancy {

struct Evidence {
  bool plausible = false;
  std::vector<std::string> findings;  ///< each with its number and threshold, e.g. "ρ(r, ŷ³) = 0.41 > 0.02"
};

/// What an effect's fit may use: the current model, the estimation record and its residual's signature.
struct FitContext {
  const AugmentedModel& model;
  const Eigen::MatrixXd& u;   ///< estimation inputs (samples × inputs)
  const Eigen::MatrixXd& y;   ///< estimation outputs
  Eigen::Index first_sample;  ///< of the estimation record in the data set (absolute time of drift, sinusoids)
  Eigen::Index skip;          ///< start-up samples of x = 0 not scored
  double Ts;
  const ResidualSignature& signature;  ///< of the current model's residual on the validation data
  /// Re-estimates the core from the estimation outputs and these core inputs (the data's inputs after the
  /// input stages, then the feedback signals) with the nominal method and order; empty when the core was
  /// given and is not ours to change.
  std::function<lti::StateSpace(const Eigen::MatrixXd& core_inputs)> refit_core;
  jobs::CancellationToken cancel;
};

/// One fitted variant of an effect (e.g. the delay of input 2, the saturation of the output).
struct EffectFit {
  AugmentedModel model;
  nlohmann::json params;  ///< physical units where possible
  int parameters = 0;     ///< the number the criterion charges
  std::string where;      ///< which signal(s): "output y1", "input u1 → output y1"
};

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  virtual Evidence evidence(const ResidualSignature& s, const AugmentedModel& m) const = 0;
  /// Its fitted variants (none when it does not apply to this model, e.g. already present).
  virtual std::vector<EffectFit> fit(const FitContext& c) const = 0;
};

/// The library, in DESIGN.md's order: delay, extra_pole, resonance, periodic_disturbance,
/// static_output_nonlinearity, static_input_nonlinearity, nonlinear_stiffness, saturation, hysteresis, bias,
/// drift, cross_coupling, time_variation.
std::vector<std::unique_ptr<Effect>> effect_library();
/// The names effect_library() has (for messages and --effects).
std::vector<std::string> effect_names();

/// The estimation cost Σ_i Σ_k ((y_ik − ŷ_ik)/σ_i)² of a model, the start-up skipped.
double simulation_cost(const AugmentedModel& m, const FitContext& c);

/// Levenberg–Marquardt (Eigen's MINPACK port) on the normalised simulation error of build(θ) over the
/// estimation record; `scale` sets each parameter's finite-difference step (10⁻⁶ · max(|θᵢ|, scaleᵢ)).
/// Returns the best θ found (θ₀ if nothing improved on it, or if the model diverges).
Eigen::VectorXd fit_by_simulation(const std::function<AugmentedModel(const Eigen::VectorXd&)>& build,
                                  const Eigen::VectorXd& theta0, const Eigen::VectorXd& scale, const FitContext& c,
                                  int max_evaluations = 400);

}  // namespace ambstudio::discrepancy
