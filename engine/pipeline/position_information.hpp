#pragma once
// The position-information check of figure 3.15 (reference section 3.4): does an LTI model of the power
// amplifier carry the rotor position in its coil currents, as the real amplifier's switching ripple does
// (sections 2.1.3, 2.1.4: the ripple's amplitude falls with the coil's air gap)? A closed-loop run of the
// simulator is recorded at a rate that resolves the ripple (table 3.2: several samples per switching
// period), an amplifier model (u_x, u_y and the implicit position inputs x, y → i1…i4) is identified at that
// rate, and the currents of both are demodulated at the switching frequency (band-pass, rectification,
// low-pass to 1 kHz, as section 3.4 describes) and regressed against the position along each coil's axis
// (coils 1 and 3 face y, 2 and 4 face x). The same sign and close slopes mean the model carries the
// position; the reference's concern was that an LTI model might not.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "amb/system_parameters.hpp"
#include "io/time_series.hpp"
#include "pipeline/amb_experiment.hpp"

namespace ambstudio::pipeline {

struct PositionInformationOptions {
  double rate_hz = 250000;  ///< recorded and identified rate: 1 MHz / 4, 8.3 samples per 30 kHz period
  double duration_s = 0.4;  ///< the excitation, after the lead-in
  /// Point 2: the chain's square orbit (0.3 A, 5 Hz) and 0.1 A random-phase multisine (5–46 Hz), which move
  /// the rotor by tens of micrometres, enough for the ripple's amplitude to follow.
  double square_amplitude_a = 0.3, square_frequency_hz = 5, multisine_amplitude_a = 0.1;
  int order = 4;                 ///< the amplifier model's order (N4SID; the chain selects 4 at the control rate)
  double band_half_width_hz = 10000;  ///< band-pass f_sw ± this
  double envelope_cutoff_hz = 1000;   ///< section 3.4: "a lowpass filter (… the time constants of the rotor, 1 kHz)"
  std::uint64_t seed = 1;
  ExperimentOptions experiment;  ///< lead-in, DCM calibration (rate and signals are set here)
};

/// One coil: its demodulated current against the position along its axis, for the simulator and the model.
struct CoilInformation {
  std::string coil, position;  ///< "i1" and "y", …
  double slope_simulator = 0, slope_model = 0;  ///< envelope per position [A/m], least squares with intercept
  double r2_simulator = 0, r2_model = 0;        ///< of those regressions (squared correlation)
};

struct PositionInformationCheck {
  std::vector<CoilInformation> coils;
  double rate_hz = 0;
  int order = 0;
  double model_fit_percent = 0;  ///< the amplifier model's mean fit of i1…i4 (NRMSE fit, %) on the held-out 30 %
  /// t, x, y (deviations, m), then env_<coil> and env_<coil>_model per coil (A), without the filters' transients.
  io::TimeSeries record;
  std::string description;
};

/// InvalidInput for options out of range (naming the field), a rate that does not resolve the switching
/// frequency (below 4 samples per period) or a run that delevitates; NumericalFailure from the estimator.
PositionInformationCheck position_information_check(const amb::SystemParameters& system, const PositionInformationOptions& options);

/// `rate_hz`, `order`, `model_fit_percent`, `coils` [{`coil`, `position`, `slope_simulator`, `slope_model`,
/// `r2_simulator`, `r2_model`}], `description`.
nlohmann::json summary_to_json(const PositionInformationCheck& check);

}  // namespace ambstudio::pipeline
