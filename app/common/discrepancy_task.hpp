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

#include "discrepancy/discrepancy_analysis.hpp"
#include "io/time_series.hpp"
#include "jobs/cancellation.hpp"
#include "lti/state_space.hpp"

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
};

struct DiscrepancyRun {
  discrepancy::DiscrepancyResult result;
  /// discrepancy::report_to_json plus "data", "model_file" (null without a model) and "units" {signal: SI
  /// unit} for every input and output whose unit the record knows.
  nlohmann::json report;
};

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

/// The linear part of an augmented model, as a state-space model the rest of the project (Bode, μ, …) can
/// use: the core with its parallel paths (resonance, cross-coupling: their states appended), its input delays
/// (a shift register of states each), the linear terms of its input and output polynomials and its output lags
/// (a state each) folded in, at the core's Ts. What is not linear is left out and listed in `left_out` (and in
/// the model's meta "left_out"): clips, polynomial terms above the first, backlash and hysteresis (play), the
/// nonlinear feedback (its columns dropped: ψ has zero slope at its centre), a time-varying gain, bias, drift
/// and sinusoids (additive signals, not a response to the inputs). Its signals are named as the data's.
lti::StateSpace linear_part(const discrepancy::AugmentedModel& m, std::vector<std::string>* left_out = nullptr);

}  // namespace ambstudio::reports
