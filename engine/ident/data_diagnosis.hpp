#pragma once
// "Is this data LTI?" (reference section 3.1): one diagnosis of a recorded input/output pair before anything
// is identified from it —
//  - stationarity (time invariance, section 3.1.2): the four-moment run test with its majority vote, for every
//    input and output signal (stats::stationarity_test);
//  - linearity (section 3.1.3): R² (3.7) of an LTI model's simulated output and the gain-based measure (3.8)
//    per output, the model given or fitted here (N4SID on the first part, measured on the rest);
//  - the windowed gain (3.9) of every output/input pair over time, with a run test on its sequence (a gain
//    that steps or drifts gives too few runs).
// The thresholds of the verdicts are options with documented defaults (engine/ident/README.md says why).
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ident/identification_data.hpp"
#include "jobs/cancellation.hpp"
#include "lti/state_space.hpp"
#include "stats/run_test.hpp"

namespace ambstudio::ident {

inline constexpr const char* kDiagnosisFormat = "ambstudio.diagnosis/1";

struct DiagnosisOptions {
  /// The run test of every signal: 60 segments, 5 % significance, classical moments (section 3.1.2).
  stats::RunTestOptions run_test;
  /// Samples per window of (3.9); 0 = the run test's segment length ⌊N / segments⌋, so that the gain sequence
  /// has as many values as each moment sequence and is judged by the same run distribution.
  Eigen::Index window = 0;
  /// (3.7): the model explains at least this fraction of the output variation. 0.9 = a noise-to-signal
  /// power ratio of 1/9 (SNR ≈ 3 in amplitude) still passes for an exact linear model.
  double min_r2 = 0.9;
  /// (3.8): every output's γ within [1/(1 + tol), 1 + tol]. 0.1: a measurement noise of 1/3 of the output's
  /// s.d. raises γ by 5 %, half the band; a gain change of 10 % fails.
  double gain_tolerance = 0.1;
  /// Without a model: the first fraction of the record estimates (N4SID, order from the singular values),
  /// the rest is where R² and γ are measured (a validation set, as section 3.1.3 advises against overfitting).
  double estimation_fraction = 0.5;
  jobs::ProgressCallback progress;
  jobs::CancellationToken cancel;
};

/// The four-moment run test of one signal.
struct SignalStationarity {
  std::string name;
  bool input = false;  ///< an input (else an output) of the data
  stats::StationarityResult test;
};

/// (3.9) of one output/input pair over consecutive windows, and the run test on that sequence.
struct GainTrack {
  std::string input, output;
  Eigen::VectorXd gain;     ///< σ{y}/σ{u} per window (units of y per unit of u)
  double whole_record = 0;  ///< σ{y}/σ{u} over the whole record: the reference of the runs (step 3)
  stats::RunCount count;
  stats::RunInterval interval;
  bool steady = false;      ///< runs within the acceptance interval
};

enum class ModelSource { Given, Fitted };

/// R² (3.7) and γ (3.8) of an LTI model's simulated output against the measured one.
struct LinearityMeasures {
  /// False when the model cannot be simulated on the data: it is unstable (section 3.1.3 defines R² for
  /// stable models) — e.g. the open-loop AMB plant fitted from closed-loop current-to-position data. The
  /// other measures stand; `reason` says why and what to do.
  bool measured = true;
  std::string reason;
  ModelSource source = ModelSource::Given;
  /// How the model was obtained: "given (continuous, ZOH-discretised at Ts)" or "n4sid order 4 on samples 0:5000".
  std::string description;
  int order = 0;                 ///< states of the model
  SampleRange evaluated;         ///< the samples R² and γ are measured on
  Eigen::VectorXd x0;            ///< initial state, least squares on the evaluated samples (ident::compare)
  Eigen::MatrixXd y_model;       ///< simulated output on the evaluated samples (samples × outputs)
  double r2_all = 0;             ///< (3.7), a fraction (1 = all variation explained)
  Eigen::VectorXd r2;            ///< (3.6) per output
  Eigen::VectorXd gain_measure;  ///< (3.8) σ{y}/σ{ŷ} per output (1 = the model's gain)
};

struct DataDiagnosis {
  Eigen::Index samples = 0;
  double Ts = 0;  ///< [s]
  std::vector<std::string> input_names, output_names;
  /// The numbers the verdicts used (the options without progress and cancellation).
  stats::RunTestOptions run_test;
  Eigen::Index window = 0;
  double min_r2 = 0, gain_tolerance = 0, estimation_fraction = 0;

  Eigen::Index segment_samples = 0;        ///< ⌊N / segments⌋
  std::vector<SignalStationarity> signals;  ///< inputs, then outputs
  /// Every signal's majority vote says stationary (a 2–2 tie does not: stats::stationarity_test).
  bool signals_stationary = false;
  std::vector<GainTrack> gains;  ///< outputs × inputs, output-major
  bool gain_steady = false;      ///< every track's runs within its interval
  /// The verdict "stationary and time-invariant": signals_stationary and gain_steady. The vote on the signals
  /// alone can miss a gain that steps (only the variance moment sees it; engine/ident/README.md).
  bool stationary = false;
  LinearityMeasures linearity;
  /// R² ≥ min_r2 and every γ within the gain tolerance (false when linearity.measured is false; the JSON
  /// says null then).
  bool linear = false;
};

/// Diagnoses `data`. With a `model` (discrete at the data's Ts, or continuous: discretised with a zero-order
/// hold) R² and γ are measured on the whole record; without one, an N4SID model is fitted on the first
/// `estimation_fraction` and measured on the rest; an unstable model leaves them unmeasured (with the reason).
/// Throws InvalidInput naming the signal, sample or option (NaN or Inf, a constant signal, too few samples for
/// the segments or the window, a model of other sizes or another Ts), Cancelled.
DataDiagnosis diagnose(const IdentificationData& data, const std::optional<lti::StateSpace>& model,
                       const DiagnosisOptions& options = {});

/// The whole diagnosis as JSON (format ambstudio.diagnosis/1; keys in engine/ident/README.md): what the CLI's
/// `diagnose` prints and writes, and what `figure diagnose` and the GUI's view read back.
nlohmann::json diagnosis_to_json(const DataDiagnosis& d);
/// Reads diagnosis_to_json's output back (y_model and x0 excepted); InvalidInput naming `where` and the field.
DataDiagnosis diagnosis_from_json(const nlohmann::json& j, const std::string& where);

/// "mean", "variance", "skewness", "kurtosis" (classical) or "median", "iqr", "bowley", "moors" (robust).
const char* moment_name(int order, stats::MomentKind kind);

}  // namespace ambstudio::ident
