#pragma once
// Validation of a dynamic-uncertainty model by the augmented model (reference sections 4.4.4 and 4.5 step 4,
// figures 4.9, 5.21, 5.22): the nominal loop plus the fitted weights with the norm-bounded Δ taken as the
// all-pass Δ = 1, driven by a sine sweep at point 1 beside the nominal loop and the nonlinear simulator. The
// frequency at which each delevitates (the rotor position leaves the retainer clearance) is the comparison
// the reference draws: "the stability margin predicted by μ-analysis will be indirectly validated if both
// the augmented model and the nonlinear simulation model delevitate at similar frequencies".
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "amb/system_parameters.hpp"
#include "io/time_series.hpp"
#include "pipeline/dynamic_uncertainty.hpp"

namespace ambstudio::pipeline {

struct AugmentedSweepOptions {
  /// A linear sine sweep (chirp) at point 1 on both axes in phase, f(t) = f0 + (f1 − f0) t / duration: section
  /// 5.3.1's 99 µm from 11 Hz to 34 Hz (figures 5.21, 5.22).
  double amplitude_m = 99e-6;
  double f0_hz = 11, f1_hz = 34;
  double duration_s = 2;
  /// The weights' common scaling α in the augmented model (the reference scaled by 10⁻⁶ before it would
  /// follow the sweep, section 5.3.1); 1 = as fitted.
  double weight_scale = 1;
  ExperimentOptions experiment;  ///< lead-in, rate, DCM calibration for the simulator run
};

/// How one model responded to the sweep.
struct SweepOutcome {
  bool levitated = true;
  double delevitation_time_s = -1;        ///< after the sweep's start, −1 if levitated
  std::optional<double> delevitation_hz;  ///< the sweep's instantaneous frequency then
  double max_radial_m = 0;                ///< largest |(x, y)| (deviation plus operating point)
};

struct AugmentedSweep {
  double weight_scale = 1;
  /// The largest α for which the augmented loop (Δ = 1) is stable (none if still stable at 10⁶): μ's
  /// guarantee says it is at least the study's scale factor 1/μ_peak, since Δ = 1 is one admissible Δ.
  std::optional<double> stable_up_to_scale;
  bool augmented_stable = true;  ///< at weight_scale
  SweepOutcome simulator, nominal, augmented;
  /// t, ref_x, ref_y, x, y (simulator), x_nominal, y_nominal, x_augmented, y_augmented, as deviations from the
  /// operating point [m], up to the simulator's end (its delevitation, if it delevitated).
  io::TimeSeries record;
  std::string description;
};

/// Runs the sweep on the simulator, the nominal loop `models` and the loop with `study`'s weights scaled by
/// α and Δ = 1. InvalidInput for bad options (naming the field); NumericalFailure for an unstable nominal loop.
AugmentedSweep augmented_sweep(const amb::SystemParameters& system, const AmbLoopModels& models, const DynamicUncertaintyStudy& study,
                               const AugmentedSweepOptions& options, const jobs::CancellationToken& cancel = {});

/// The augmented loop: the study's weights scaled by α, closed with Δ = 1 (inputs r1_x, r1_y, r2_x, r2_y; outputs x, y).
lti::StateSpace augmented_loop(const AmbLoopModels& models, const DynamicUncertaintyStudy& study, double weight_scale);

/// `weight_scale`, `stable_up_to_scale`, `augmented_stable`, and per model (`simulator`, `nominal`, `augmented`)
/// {`levitated`, `delevitation_time_s`, `delevitation_hz`, `max_radial_m`} (null where levitated), `description`.
nlohmann::json summary_to_json(const AugmentedSweep& sweep);

}  // namespace ambstudio::pipeline
