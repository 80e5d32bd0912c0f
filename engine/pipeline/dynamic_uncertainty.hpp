#pragma once
// Dynamic uncertainty in one subsystem of the identified AMB loop (reference sections 4.4.2, 5.3 and 5.4):
//   1. the same position reference goes to the nonlinear simulator and to the closed-loop LTI model, and the
//      subsystem's input and output signals are recorded in both (section 4.4.2 step 2; the LTI loop's are
//      outputs of the interconnection, AmbLoopOptions::subsystem_signals);
//   2. per SISO channel m → n of the subsystem, the ETFEs G = Y_n/X_m of the simulator and Ḡ = Ȳ_n/X̄_m of the
//      LTI loop give the mismatch of each model of table 4.1 (mismatch_magnitude);
//   3. a weight is fitted to each channel's additive ETFE (section 4.4.3, engine/uncertainty);
//   4. the loop with G_nm + W_nm δ_nm on every channel ((4.29)–(4.30), one complex scalar per channel) is an
//      upper LFT whose N11 part μ is computed on; the weight scale factor is the largest common scaling of
//      the weights for which μ stays below 1 (the reference's 0.0013 and 0.0012).
// The reference excites "each axis independently to minimize cross-talk" (section 4.4.2): one experiment per
// axis, and each channel's ETFE is taken from the experiment that excites its input most.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "amb/system_parameters.hpp"
#include "jobs/cancellation.hpp"
#include "lti/state_space.hpp"
#include "pipeline/amb_experiment.hpp"
#include "pipeline/amb_loop_model.hpp"
#include "uncertainty/weight_fit.hpp"

namespace ambstudio::pipeline {

enum class UncertainSubsystem { Amplifier, Plant, SelfSensing };
/// "amplifier", "plant", "self_sensing"; InvalidInput naming the text and the choices otherwise.
UncertainSubsystem uncertain_subsystem_from_string(const std::string& text);
const char* to_string(UncertainSubsystem subsystem);
/// Its name in prose: "power amplifier", "AMB plant", "DCM self-sensing module".
const char* label(UncertainSubsystem subsystem);

/// The six models of table 4.1, in its order.
enum class MismatchModel {
  Additive,                      ///< G = Ḡ + WΔ (4.12): W = G − Ḡ (4.18), (4.20)
  MultiplicativeInput,           ///< G = Ḡ(I + WΔ) (4.13): W = Ḡ⁻¹G − I (4.21), (4.23)
  MultiplicativeOutput,          ///< G = (I + WΔ)Ḡ (4.14): W = GḠ⁻¹ − I (4.24)
  InverseAdditive,               ///< G = Ḡ(I − WΔḠ)⁻¹ (4.15): W = Ḡ⁻¹ − G⁻¹ (4.25)
  InverseMultiplicativeInput,    ///< G = Ḡ(I − WΔ)⁻¹ (4.16): W = I − G⁻¹Ḡ (4.26)
  InverseMultiplicativeOutput,   ///< G = (I − WΔ)⁻¹Ḡ (4.17): W = I − ḠG⁻¹ (4.27)
};
inline constexpr std::array<MismatchModel, 6> kMismatchModels = {
    MismatchModel::Additive,        MismatchModel::MultiplicativeInput,        MismatchModel::MultiplicativeOutput,
    MismatchModel::InverseAdditive, MismatchModel::InverseMultiplicativeInput, MismatchModel::InverseMultiplicativeOutput};
/// "additive", "multiplicative_input", …, "inverse_multiplicative_output".
const char* to_string(MismatchModel model);

/// |W(jω)| of `model` at each frequency from the channel's measured and nominal ETFEs, as the equations above
/// (Δ at its bound |Δ| = 1). The models are written for the SISO channel, where the input and output
/// multiplicative forms coincide, as do the two inverse multiplicative ones (section 4.4.2, after (4.30)).
Eigen::VectorXd mismatch_magnitude(MismatchModel model, const Eigen::VectorXcd& measured, const Eigen::VectorXcd& nominal);

struct DynamicUncertaintyOptions {
  UncertainSubsystem subsystem = UncertainSubsystem::Plant;
  /// The reference at point 1: a random-phase multisine per axis, peak amplitude_m, lines f0_hz … f1_hz spaced
  /// 1/period_s (section 5.3.1 and 5.4: 100 µm, 5–26 Hz, region A). It repeats `periods` times; the first
  /// period lets the start-up decay, the others are averaged (a periodic input makes the ETFE leakage-free).
  double amplitude_m = 100e-6;
  double f0_hz = 5, f1_hz = 26;
  double period_s = 4;
  int periods = 2;  ///< ≥ 2
  std::uint64_t seed = 11;
  uncertainty::WeightFitOptions fit;  ///< per channel (lowest-order, 3 dB by default)
  /// The μ sweep: log points from fmin_hz to the Nyquist frequency, plus DC.
  double mu_fmin_hz = 0.1;
  int mu_points = 1000;
  ExperimentOptions experiment;  ///< lead-in, rate (the control rate)
  jobs::ProgressCallback progress;
  jobs::CancellationToken cancel;
};

/// One SISO channel input → output of the subsystem.
struct ChannelMismatch {
  std::string input, output;
  std::string excited_axis;  ///< the experiment its ETFE is from ("x" or "y")
  std::vector<double> frequency_hz;  ///< the multisine's lines
  Eigen::VectorXcd measured, nominal;  ///< G = Y/X (simulator) and Ḡ = Ȳ/X̄ (LTI loop) at those lines
  std::array<Eigen::VectorXd, 6> mismatch;  ///< |W| per model, in kMismatchModels' order
  uncertainty::WeightFit weight;  ///< fitted to the additive mismatch (the reference's only usable model, section 4.4.2)
};

/// The spectra of the subsystem's signals in one experiment at the multisine's lines.
struct ExperimentSpectra {
  std::string axis;                    ///< the excited axis, "x" or "y"
  std::vector<std::string> names;      ///< the subsystem's inputs, then its outputs
  Eigen::MatrixXcd measured, nominal;  ///< lines × names: X, Y (simulator) and X̄, Ȳ (LTI loop)
};

struct DynamicUncertaintyStudy {
  UncertainSubsystem subsystem = UncertainSubsystem::Plant;
  std::vector<ExperimentSpectra> experiments;  ///< x, then y
  std::vector<ChannelMismatch> channels;
  /// The loop with the weighted channels: inputs w_<out>_<in> per channel, then r1_x, r1_y, r2_x, r2_y;
  /// outputs z_<out>_<in> per channel, then x, y (the upper LFT w = Δ z, Δ = diag(δ_k), weights at scale 1).
  lti::StateSpace M = lti::StateSpace::gain(Eigen::MatrixXd::Zero(1, 1));
  std::string blocks;        ///< "c1,c1,…": one complex scalar per channel
  nlohmann::json mu;         ///< format ambstudio.mu/1 (mu::mu_study_json on M's N11), with "source"
  /// 1/μ_peak: μ is homogeneous of degree one in the weights (N11 = α N11(1) when every weight is scaled by α),
  /// so this is exactly the largest common scaling with μ_peak ≤ 1.
  double scale_factor = 0;
  /// The weights are measured on the multisine's band only; beyond it μ rests on their extrapolation. The
  /// peak of the upper bound inside the band [f0_hz, f1_hz] and its scale factor, beside the whole sweep's (a
  /// warning in `mu` says when the whole sweep's peak lies outside the band).
  double band_f0_hz = 0, band_f1_hz = 0;
  double mu_peak_in_band = 0, peak_in_band_hz = 0, scale_factor_in_band = 0;
  std::string description;
  lti::StateSpace n11() const;
};

/// InvalidInput naming the option unless every option is in range (what dynamic_uncertainty_study checks first;
/// callers check before a long chain runs).
void check_dynamic_uncertainty_options(const DynamicUncertaintyOptions& options);

/// Runs the procedure above on `system` with the identified loop `models` (loop_models of identify_amb).
/// InvalidInput for bad options, a subsystem the loop does not have (amplifier or DCM module of a sensed bearing)
/// or a run that delevitates; NumericalFailure for an unstable nominal loop (there is no margin) or a weight
/// without a state-space model; Cancelled.
DynamicUncertaintyStudy dynamic_uncertainty_study(const amb::SystemParameters& system, const AmbLoopModels& models,
                                                  const DynamicUncertaintyOptions& options);

/// The subsystem with each listed channel's weight added, G_nm + W_nm w_k with z_k = W_nm u_m: inputs w_k then
/// the subsystem's, outputs z_k then the subsystem's; the weights discretized by Tustin at the subsystem's Ts.
lti::StateSpace with_additive_weights(const lti::StateSpace& subsystem, const std::vector<ChannelMismatch>& channels,
                                      double scale = 1);

/// `models` with the study's subsystem replaced by with_additive_weights(subsystem, study.channels, scale): what
/// close_amb_loop makes the study's M of (scale 1), or the augmented model of (with Δ = 1, augmented_sweep.hpp).
AmbLoopModels weighted_loop_models(const AmbLoopModels& models, const DynamicUncertaintyStudy& study, double scale = 1);

/// `subsystem`, `channels` [{`input`, `output`, `excited_axis`, `order_num`, `order_den`, `max_under_db`,
/// `max_over_db`, `within_tolerance`, `peak_additive`, `peak_additive_hz`}], `blocks`, `scale_factor`, `band_hz`
/// [f0, f1], `mu_peak_in_band`, `peak_in_band_hz`, `scale_factor_in_band`, `description`, and the μ study's
/// `mu_upper_peak`, `mu_lower_peak`, `peak_frequency_hz`, `margin`, `warnings`.
nlohmann::json summary_to_json(const DynamicUncertaintyStudy& study);

/// One channel as an ETFE file (CSV) that `weights --etfe` reads: frequency_hz, magnitude (the additive
/// mismatch), the measured and nominal ETFEs (re, im) and the other five models' magnitudes.
std::string channel_etfe_csv(const ChannelMismatch& channel);

}  // namespace ambstudio::pipeline
