#pragma once
// The residual-to-effect workflow (issue 12; the reference stops where it starts, sections 5.3–5.4, 6.3):
//   1. the model: given (a state-space model, ZOH-discretised at the data's Ts if continuous) or fitted here
//      on the estimation part (ident::identify, method and order of the options);
//   2. its residual on the validation part and the baseline error (NRMSE, R², RMS per output);
//   3. the residual's signature (residual_signature.hpp);
//   4.–5. greedy selection: every plausible effect of the library (effect.hpp) is fitted on the estimation
//      part and scored on the validation part; the best is kept if the rule of selection_rule.hpp accepts
//      it; then again from the augmented model, until the residual is white and input-independent, nothing
//      helps, or `max_effects` are in;
//   6. the report: effects with evidence and parameters, errors before and after, signatures before and after.
// The model is scored on the whole validation part from the core state estimated on it; fitted on the
// estimation part from x = 0, the start-up of its slowest mode (transient_samples) not scored.
// An unstable model (an open-loop unstable plant measured in closed loop) cannot be simulated: it predicts one
// step ahead, only its unstable modes corrected by the measured outputs (AugmentedModel::correction).
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>
#include "discrepancy/augmented_model.hpp"
#include "discrepancy/effect.hpp"
#include "discrepancy/residual_signature.hpp"
#include "discrepancy/selection_rule.hpp"
#include "ident/identification_data.hpp"
#include "ident/identify.hpp"
#include "jobs/cancellation.hpp"

namespace ambstudio::discrepancy {

inline constexpr const char* kReportFormat = "ambstudio.discrepancy/1";

struct DiscrepancyOptions {
  /// The effects to consider (names of effect_names()); empty = the whole library.
  std::vector<std::string> effects;
  /// Without a given model: the nominal fit's method, order (0 = from the singular values) and focus. PEM in
  /// simulation focus by default: the analysis scores the simulation error, and a prediction-focused model of
  /// a lightly damped plant can be (just) unstable in simulation.
  ident::Method method = ident::Method::Pem;
  int order = 0;
  ident::PemFocus focus = ident::PemFocus::Simulation;
  int max_effects = 4;
  /// An effect must cut the validation NRMSE (root mean square over outputs) by this fraction: 2 %, so that a
  /// parameter that fits noise is not kept for a criterion gain alone.
  double min_improvement = 0.02;
  /// The validation part is scored whole from the core state estimated on it (estimate_initial_state), as
  /// MATLAB's compare does; false: from x = 0, its start-up skipped. The estimation part's fits always skip it.
  bool estimate_initial_state = true;
  /// At most this fraction of a part is start-up not scored (the core's slowest mode decaying to 1 %).
  double max_transient_fraction = 0.1;
  SignatureOptions signature;
  jobs::ProgressCallback progress;
  jobs::CancellationToken cancel;
};

/// One hypothesis as the selection saw it in one round.
struct HypothesisScore {
  std::string name, where;
  Evidence evidence;
  bool fitted = false;          ///< plausible and fitted (else only its evidence is reported)
  nlohmann::json params;
  int parameters = 0;
  double gain = 1;              ///< validation combined NRMSE after / before
  double criterion_change = 0;  ///< ΔAIC on the validation part (negative = better)
  bool accepted = false;
  std::string verdict;          ///< why it was accepted or not
};

/// Scores a fitted hypothesis (its `parameters` on top of `parameters` already in) whose validation errors go
/// from `before` to `after`: sets `gain`, `criterion_change` and `verdict` ("candidate", or why not, by
/// selection_rule's rejection) and says whether it may be accepted.
bool score_hypothesis(HypothesisScore& h, const ErrorMeasures& before, const ErrorMeasures& after, Eigen::Index samples,
                      int parameters, double min_improvement);

struct SelectionRound {
  std::vector<HypothesisScore> hypotheses;  ///< the best variant of each effect, best gain first
};

struct FoundEffect {
  std::string name, where;
  std::vector<std::string> evidence;
  nlohmann::json params;
  int parameters = 0;
  double gain = 1;
  ErrorMeasures after;  ///< validation errors with this effect and those before it
};

struct DiscrepancyResult {
  std::vector<std::string> input_names, output_names;
  double Ts = 0;
  ident::DataSplit split;
  std::string model_source;  ///< "given (…)" or "fitted: n4sid order 2 on samples A:B"
  bool prediction = false;   ///< the core is unstable: residuals are one-step prediction errors (model.correction)
  bool initial_state_estimated = false;  ///< validation scored whole from estimate_initial_state (else from 0)
  Eigen::Index skip_estimation = 0, skip_validation = 0;
  ErrorMeasures baseline, final;
  ResidualSignature signature_before, signature_after;
  std::vector<SelectionRound> rounds;
  std::vector<FoundEffect> effects;  ///< in the order they were accepted
  std::string stop_reason;
  AugmentedModel model;  ///< the augmented model
  /// Validation record: measured, baseline and final model outputs (samples × outputs), time from 0 at the
  /// validation part's first sample.
  Eigen::MatrixXd y_validation, y_baseline, y_final;
};

/// Runs the workflow. Throws InvalidInput (names or sizes of the model and data disagree, a bad split,
/// an unknown effect, data too short for the signature or with NaN), NumericalFailure (an unstable model
/// whose unstable modes the outputs do not see, so that no predictor corrects them), Cancelled.
DiscrepancyResult analyse_discrepancy(const ident::IdentificationData& data, const ident::DataSplit& split,
                                      const std::optional<lti::StateSpace>& model, const DiscrepancyOptions& options = {});

/// The report (format ambstudio.discrepancy/1; keys in engine/discrepancy/README.md): `baseline` and `final`
/// {nrmse, r2, rms} per output, `effects` [{name, where, evidence, params, gain}], the rounds, the
/// signatures and the validation traces (for figures).
nlohmann::json report_to_json(const DiscrepancyResult& r);

/// The augmented model as JSON (format ambstudio.augmented_model/1: its core as a model file's object, and
/// the stages), and back; InvalidInput naming `where` and the field.
nlohmann::json augmented_model_to_json(const AugmentedModel& m);
AugmentedModel augmented_model_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace ambstudio::discrepancy
