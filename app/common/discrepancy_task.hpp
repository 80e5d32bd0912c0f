#pragma once
// The residual-to-effect analysis (engine/discrepancy, issue 12) as `ambstudio-cli discrepancy` and the GUI's
// "Residual → effect" dock both run it: one task type, one engine call, one report (the engine's
// report_to_json plus what only the application knows: the data's name and units, the model's file or
// project name). No Qt here: the engine-only build's command line uses it too.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "amb/system_parameters.hpp"
#include "discrepancy/discrepancy_analysis.hpp"
#include "io/time_series.hpp"
#include "jobs/cancellation.hpp"
#include "lti/state_space.hpp"
#include "pipeline/simulator_discrepancy.hpp"

namespace ambstudio::reports {

struct DiscrepancyTask {
  std::shared_ptr<const io::TimeSeries> record;
  std::string data_name;  ///< the file or project entry the record came from
  std::vector<std::string> inputs, outputs;
  std::shared_ptr<const lti::StateSpace> model;  ///< null: a linear model is fitted on the estimation part
  std::string model_name;
  /// The estimation and validation parts; without them the first `fraction` of the record estimates.
  std::optional<ident::DataSplit> split;
  double fraction = 0.5;
  /// Effects, the nominal fit, limits. Its progress and cancel are replaced by run_discrepancy's.
  discrepancy::DiscrepancyOptions options;

  /// The physics model instead of a state-space one (issue 12's "simulator system"): set, the simulator variant
  /// runs (pipeline::simulator_discrepancy). The record is then the run as `simulate` records it — from the
  /// simulator's start (the rotor at the centre), absolute values, at a rate of 1 MHz / integer — `inputs` are
  /// its two excitation channels (x, y) in the SI units of `point` (m at 1 and 3, A at 2; at point 1 a
  /// `simulate` record's ref_x, ref_y), `outputs` recorded signals of the system. `fraction` splits it
  /// (in (0.1, 0.9); `split` is refused); options.effects (names of pipeline::simulator_effect_names()),
  /// max_effects and min_improvement apply, `model` and the nominal fit's options do not.
  std::optional<amb::SystemParameters> system;
  std::string system_name;  ///< the bundled name, file or project entry it came from
  int point = 1;            ///< injection point: 1 reference, 2 controller output, 3 output
  /// false (default): the input columns are recorded signals of a `simulate` record (ref_x, ref_y), which the
  /// record's linear-phase anti-alias filter shows half a period late (the held staircase's mean): the held
  /// sample k is taken as (r_k + r_{k+1}) / 2 (exact for smooth excitations to (ωT)²/8; measured: the correct
  /// model's NRMSE 1.25 % → 0.017 % on a 40 Hz spiral). true: the columns are the held samples themselves
  /// (an excitation file, a test rig's DAC values).
  bool held_inputs = false;
};

struct DiscrepancyRun {
  discrepancy::DiscrepancyResult result;
  /// discrepancy::report_to_json plus "data", "model_file" (null without a model) and "units" {signal: SI
  /// unit} for every input and output whose unit the record knows.
  nlohmann::json report;
  /// The simulator variant's result (with DiscrepancyTask::system; `result` is then empty and `report` is
  /// pipeline::simulator_discrepancy_to_json plus "data", "system", "point", "inputs", "units").
  std::optional<pipeline::SimulatorDiscrepancyResult> simulator;
};

/// Whether `--model` text names a simulator system rather than a state-space model file: a bundled system
/// name (amb::bundled_system_names()), or a JSON file whose top-level object has no "kind" (a system file has
/// "format": 1 and system keys; a model file says "kind": "state_space"). A file that cannot be read or parsed
/// is not a system (io::read_model then says what is wrong with it).
bool names_a_system(const std::string& model);

/// Reads the signals, checks the split (InvalidInput naming the range) and runs the analysis; the engine's
/// InvalidInput, NumericalFailure and Cancelled pass through.
DiscrepancyRun run_discrepancy(const DiscrepancyTask& task, const jobs::ProgressCallback& progress,
                               const jobs::CancellationToken& cancel);

/// The report without its large parts (signatures, traces, the augmented model): the command's JSON summary
/// and what the GUI's Properties show.
nlohmann::json discrepancy_summary(nlohmann::json report);

/// A few lines for people: the model, the baseline, each effect with its parameters, the final errors and
/// why the selection stopped.
std::string discrepancy_text(const discrepancy::DiscrepancyResult& r);
/// The same lines for the simulator variant.
std::string simulator_discrepancy_text(const pipeline::SimulatorDiscrepancyResult& r, const std::string& system_name);

/// The linear part of an augmented model, as a state-space model the rest of the project (Bode, μ, …) can
/// use: the core with its parallel paths (resonance, cross-coupling: their states appended), its input delays
/// (a shift register of states each), the linear terms of its input and output polynomials and its output lags
/// (a state each) folded in, at the core's Ts. What is not linear is left out and listed in `left_out` (and in
/// the model's meta "left_out"): clips, polynomial terms above the first, backlash and hysteresis (play), the
/// nonlinear feedback (its columns dropped: ψ has zero slope at its centre), a time-varying gain, bias, drift
/// and sinusoids (additive signals, not a response to the inputs). Its signals are named as the data's.
lti::StateSpace linear_part(const discrepancy::AugmentedModel& m, std::vector<std::string>* left_out = nullptr);

}  // namespace ambstudio::reports
