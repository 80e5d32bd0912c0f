#pragma once
// The residual-to-effect workflow (issue 12) with the physics model as the model: a bundled or user system
// without the effect, the measured record of one closed-loop experiment whose excitation is known, and the
// simulator's own undeclared-effect keys as the hypotheses. Each hypothesis is fitted by re-simulating the
// experiment (a bounded golden-section search on its key, on the estimation samples' error) and scored on the
// validation samples with discrepancy's selection rule (selection_rule.hpp). The residual's signature is
// discrepancy::residual_signature's, with no LTI core to filter through (its G-filtered functions read 0).
#include <map>
#include <string>
#include <vector>
#include "amb/system_parameters.hpp"
#include "discrepancy/discrepancy_analysis.hpp"
#include "pipeline/amb_experiment.hpp"

namespace ambstudio::pipeline {

struct SimulatorDiscrepancyOptions {
  /// Hypotheses (names of simulator_effect_names()); empty = all.
  std::vector<std::string> effects;
  std::vector<std::string> outputs = {"x", "y"};  ///< recorded signals compared with the measured ones
  double estimation_fraction = 0.5;  ///< the first part of the record fits, the rest scores
  int max_effects = 3;
  double min_improvement = 0.02;
  int search_evaluations = 14;       ///< simulations per golden-section search (each narrows the bracket by 0.618)
  /// Stop below this validation NRMSE: the simulator is deterministic, so after the right effect what is left
  /// is the search's resolution (0.01–0.03 %), which another key would "improve" as happily as the right one.
  double negligible_nrmse = 1e-3;
  ExperimentOptions experiment;      ///< lead-in, rate (signals are set from `outputs`)
  /// What `measured` is: false = run_experiment's record (a quiet lead-in of experiment.settle_s first, the
  /// operating point subtracted); true = the run from the simulator's start as `simulate` records it (the
  /// excitation from t = 0, no lead-in, absolute values: what `simulate --out` writes). Only the absolute
  /// record keeps the operating point, and so the offsets that misalignment makes.
  bool absolute_record = false;
  discrepancy::SignatureOptions signature;
  jobs::ProgressCallback progress;
  jobs::CancellationToken cancel;
};

struct SimulatorDiscrepancyResult {
  std::vector<std::string> output_names;
  Eigen::Index estimation_samples = 0, samples = 0;
  bool absolute_record = false;  ///< as the options'
  discrepancy::ErrorMeasures baseline, final;
  discrepancy::ResidualSignature signature_before, signature_after;
  std::vector<discrepancy::SelectionRound> rounds;
  std::vector<discrepancy::FoundEffect> effects;
  std::map<std::string, double> fitted;  ///< the system keys the accepted effects set, SI units
  std::string stop_reason;
  int simulations = 0;
};

/// The hypotheses' names: sensor_delay, sensor_gain_error, imbalance, amplifier_dead_time, eddy_currents,
/// hysteresis, misalignment.
std::vector<std::string> simulator_effect_names();

/// Runs the workflow: `measured` holds the experiment's record as run_experiment returns it (deviations from
/// the operating point at the experiment's rate, columns `outputs`), or with `absolute_record` as `simulate`
/// records the run. InvalidInput for a record of another length
/// or without the outputs, an unknown effect; NumericalFailure if the model itself delevitates on the excitation.
SimulatorDiscrepancyResult simulator_discrepancy(const amb::SystemParameters& model, const AmbExperiment& experiment,
                                                 const io::TimeSeries& measured,
                                                 const SimulatorDiscrepancyOptions& options = {});

/// `baseline`, `final` ({nrmse, r2, rms} per output, combined_nrmse), `effects` ({name, where, evidence, params,
/// parameters, gain, after}) as discrepancy's report, `outputs`, `record` ("deviations" or "absolute"), `fitted` {key: value}, `rounds`, `stop_reason`,
/// `simulations`, format "ambstudio.simulator_discrepancy/1".
nlohmann::json simulator_discrepancy_to_json(const SimulatorDiscrepancyResult& r);

}  // namespace ambstudio::pipeline
