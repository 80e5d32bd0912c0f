#pragma once
// The identified AMB loop with parametric uncertainty in the PID gains (reference section 5.2, table 5.1):
// k = k0 (1 + P δ), |δ| ≤ 1, one δ per varied gain shared by both axes (the decoupled PID has one kp, ki, kd),
// pulled out of the loop as an upper LFT: M has the uncertainty channels first, w = Δ z with Δ = diag(δ_k I2),
// so that `mu` (the N11 part, blocks r2,…) and `montecarlo --model` (the whole M) take it as it is.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "amb/system_parameters.hpp"
#include "jobs/cancellation.hpp"
#include "lti/state_space.hpp"
#include "pipeline/amb_loop_model.hpp"
#include "validate/parameter_variation.hpp"

namespace ambstudio::pipeline {

struct PidGains {
  double kp = 0, ki = 0, kd = 0;  ///< A/m, A/(m s), A s/m
  double sample_period_s = 0;
  /// The system's own PID (kp, ki, kd at 1/control_frequency).
  static PidGains of(const amb::SystemParameters& system);
};

struct UncertainLoop {
  /// Inputs w_<gain>_x, w_<gain>_y per varied gain, then r1_x, r1_y, r2_x, r2_y; outputs z_<gain>_x,
  /// z_<gain>_y per varied gain, then x, y.
  lti::StateSpace M = lti::StateSpace::gain(Eigen::MatrixXd::Zero(1, 1));
  std::string blocks;  ///< "r2,r2,…": one repeated real scalar per varied gain
  int uncertainty_channels = 0;  ///< 2 per varied gain
  /// The N11 part (z ← w), what μ is computed on.
  lti::StateSpace n11() const;
};

/// InvalidInput unless each variation is a PID gain (kp, ki, kd), given once, and not ki of a PD (ki0 = 0).
void check_pid_variations(const std::vector<validate::ParameterVariation>& variations, const PidGains& gains);

/// The loop of `models` with its controller replaced by the PID `gains` whose listed gains vary (keys kp, ki,
/// kd; validate::parse_variations reads "K_P=±80%"). The PID's integral and difference of the error are
/// its own states, so the uncertain controller has no states beyond the PID's: with x = [T Σ_{j<k} e_j,
/// e_{k−1}] per axis, z_kp = P kp0 e, z_ki = P ki0 (x1 + T e), z_kd = P kd0 (e − x2)/T and u += w.
/// InvalidInput as check_pid_variations.
UncertainLoop controller_uncertainty_loop(AmbLoopModels models, const PidGains& gains,
                                          const std::vector<validate::ParameterVariation>& variations);

/// The uncertain loop and its μ study as `mu` computes it (mu::mu_study_json: 1,000 log points from 0.1 Hz
/// to Nyquist plus DC, the exact margin for one or two gains), format ambstudio.mu/1 with "source".
struct ControllerUncertaintyStudy {
  UncertainLoop loop;
  nlohmann::json mu;
};
ControllerUncertaintyStudy controller_uncertainty_study(const AmbLoopModels& models, const PidGains& gains,
                                                        const std::vector<validate::ParameterVariation>& variations,
                                                        const std::string& source, const jobs::CancellationToken& cancel);

/// What a summary shows of a study: {`blocks`, `mu_upper_peak`, `mu_lower_peak`, `peak_frequency_hz`, `margin`,
/// `exact_margin`} (null where absent).
nlohmann::json study_summary(const ControllerUncertaintyStudy& study);

}  // namespace ambstudio::pipeline
