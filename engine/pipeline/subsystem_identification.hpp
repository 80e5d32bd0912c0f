#pragma once
// The AMB subsystem chain of reference sections 3.4 and 5.1 (figure 3.14): one closed-loop experiment on the
// nonlinear simulator, excited at point 2; from its record the power amplifier (u_x, u_y and the implicit
// inputs x, y → i1…i4; simulation focus, stable), the AMB plant (i1…i4 → x, y; prediction focus, unstable)
// and the DCM self-sensing module (i1 → y_dcm; prediction focus, low order) are identified; with the known
// PID they close the LTI loop, which is validated against the nonlinear simulator on three signals at
// point 1 (section 5.1.2, figures 5.6–5.8): (a) the estimation signal at another amplitude, (b) another
// rectangular wave, (c) a 5–46 Hz random-phase multisine. A sensed bearing (section 5.2.4) gives one plant,
// u_x, u_y → x, y, with the amplifiers inside.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "amb/system_parameters.hpp"
#include "ident/identify.hpp"
#include "jobs/cancellation.hpp"
#include "lti/state_space.hpp"
#include "pipeline/amb_experiment.hpp"
#include "pipeline/amb_loop_model.hpp"

namespace ambstudio::pipeline {

/// How one subsystem is estimated: one model per candidate order; the combination of candidates whose closed
/// loop simulates the estimation experiment best is kept (section 5.1.2's selection, made automatic).
struct SubsystemSettings {
  ident::Method method = ident::Method::Pem;  ///< PEM refines the N4SID estimate
  ident::PemFocus focus = ident::PemFocus::Prediction;
  std::vector<int> orders;  ///< candidate orders (each ≥ 1)
};

struct AmbIdentificationOptions {
  /// Estimation experiment at point 2 (section 5.1.1): a square orbit (a rectangular wave on x with y a
  /// quarter period behind) plus a random-phase multisine in region A, on both axes, in amperes.
  double square_amplitude_a = 0.3;
  double square_frequency_hz = 5;
  double multisine_amplitude_a = 0.1;
  double multisine_f0_hz = 5, multisine_f1_hz = 46;  ///< the reference's region-A band at point 2
  double estimation_duration_s = 2;
  /// Validation at point 1: (a) the square orbit at this amplitude, (b) a rectangular wave in phase on both
  /// axes (a diagonal stroke through the centre) at b_frequency_hz, (c) the 5–46 Hz multisine, peak
  /// c_amplitude_m per axis (figure 5.8: 100 µm).
  double a_amplitude_m = 40e-6;
  double b_amplitude_m = 40e-6;
  double b_frequency_hz = 8;
  double c_amplitude_m = 100e-6;
  double validation_duration_s = 1;
  /// Share of the estimation record the subsystems are estimated on; the rest validates each one alone.
  double estimation_fraction = 0.8;
  SubsystemSettings amplifier{ident::Method::Pem, ident::PemFocus::Simulation, {2, 4, 6}};
  /// The plant's physical order is 4 (position and velocity per axis, the coils' dynamics are in the amplifier).
  SubsystemSettings plant{ident::Method::Pem, ident::PemFocus::Prediction, {4, 6, 8}};
  /// The amplifier's inputs: u_x, u_y and the rotor position x, y as implicit inputs (section 3.4; default), or
  /// u_x, u_y alone.
  bool amplifier_position_inputs = true;
  /// The DCM module's inputs: i1 and the rotor's y position as an implicit input (default), or i1 alone as in
  /// the reference. The DCM estimate is made from the ripple of i1, which the position sets (the inductance
  /// falls with the air gap, section 2.1.3), and from its mean (B̂); at the control rate the ripple is filtered
  /// out of i1, so an i1-only model can only learn the loop's own i1–y correlation (an unstable copy of the
  /// plant, section 5.1.2) and the position information has nowhere to enter. Section 3.4's rule for the
  /// amplifier — model every variable the output depends on — applied to the DCM module gives (i1, y).
  bool self_sensing_position_input = true;
  /// With the position input the module is a stable sensor: simulation focus; the reference's i1-only module is
  /// unstable and needs prediction focus (section 5.1.2).
  SubsystemSettings self_sensing{ident::Method::Pem, ident::PemFocus::Simulation, {1, 2, 3}};
  /// Among the stable combinations whose estimation R² lies within this many percentage points of the best,
  /// the one with the fewest states is kept (then the higher R²). Closer than this, the estimation experiment
  /// cannot tell the combinations apart, and the choice would follow the rounding of the linear algebra: on the
  /// sensed bearing, orders 6 and 8 are 10⁻⁵ points apart, and rounding changes of the order of 10⁻¹⁶ flipped
  /// the choice between them (engine/pipeline/README.md). 0: the highest R² alone.
  double selection_tolerance_percent = 0.01;
  ExperimentOptions experiment;  ///< lead-in, rate (default 10 kHz, the control rate)
  std::uint64_t seed = 1;        ///< the multisines' phases
  jobs::ProgressCallback progress;
  jobs::CancellationToken cancel;
};

/// One identified subsystem.
struct SubsystemFit {
  std::string name;  ///< "amplifier", "plant", "self_sensing"
  std::vector<std::string> inputs, outputs;
  SubsystemSettings settings;
  ident::IdentificationResult result;  ///< model (inputs and outputs named as above), fit on the held-out part
};

/// The LTI closed loop against the nonlinear simulator on one validation signal.
struct ClosedLoopCheck {
  std::string name;         ///< "a", "b", "c"
  std::string description;  ///< the excitation
  bool levitated = true;    ///< false: the nonlinear run delevitated (no R²)
  double delevitation_time = -1;  ///< s after the excitation's start, −1 if levitated
  std::optional<double> r2_x, r2_y;  ///< R² (3.6) of x and y [%] of the LTI loop against the simulator; none if either is unstable
  io::TimeSeries record;    ///< t, ref_x, ref_y, x, y measured and x_model, y_model (deviations, m)
};

/// One combination of candidate models, closed with the PID and simulated on the estimation experiment.
struct CandidateLoop {
  std::vector<int> orders;  ///< per subsystem, in the order of AmbIdentificationResult::subsystems
  bool stable = false;
  std::optional<double> r2;  ///< R² (3.7) of x and y together [%] on the estimation record; none if unstable
  std::string note;          ///< why a combination could not be closed (singular algebraic loop)
};

struct AmbIdentificationResult {
  bool self_sensing = false;
  std::vector<SubsystemFit> subsystems;  ///< the selected models
  std::vector<CandidateLoop> candidates; ///< every combination tried (selection_tolerance_percent says which is kept)
  std::vector<std::string> rejected_fits;  ///< candidate orders an estimator refused, with the reason
  lti::StateSpace closed_loop = lti::StateSpace::gain(Eigen::MatrixXd::Zero(2, 4));  ///< inputs r1_x, r1_y, r2_x, r2_y; outputs x, y (close_amb_loop)
  bool stable = false;          ///< of the closed loop
  std::vector<ClosedLoopCheck> checks;  ///< a, b, c
  std::vector<std::string> operating_point_names;
  Eigen::VectorXd operating_point;  ///< of the estimation run, per recorded signal (SI)
  std::string description;
};

/// Runs the chain on `system` (its own PID closes the loop). InvalidInput for a system with a state-space
/// controller (the chain needs the PID's LTI form), bad options, or an estimation run that delevitates;
/// NumericalFailure from the estimators or a singular algebraic loop; Cancelled.
AmbIdentificationResult identify_amb(const amb::SystemParameters& system, const AmbIdentificationOptions& options);

/// The selected models with the system's PID, as close_amb_loop takes them (for controller_uncertainty_loop).
AmbLoopModels loop_models(const AmbIdentificationResult& r, const amb::SystemParameters& system);

/// `self_sensing`, `stable`, `selected_orders` {subsystem: order}, `estimation_r2` (the selected loop's, %),
/// `candidates` [{`orders`, `stable`, `r2`}], `rejected_fits`, `closed_loop_poles` ([re, im], z-plane), `closed_loop_r2` {`a`,`b`,`c`: {`x`,`y`}
/// in %, null where the run delevitated}, `checks` [{`name`, `description`, `levitated`, `delevitation_time`}],
/// `subsystems` [{`name`, `inputs`, `outputs`, `focus`, and ident::summary_to_json's keys}], `operating_point`
/// {signal: value}, `description`.
nlohmann::json summary_to_json(const AmbIdentificationResult& r);

}  // namespace ambstudio::pipeline
