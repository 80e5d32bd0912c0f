#pragma once
// The robustness analyses of issue 13 as the GUI runs them: the same composition of the engine as the
// commands `ambstudio-cli mu`, `weights` and `montecarlo` (app/cli/*_command.cpp), each returning its result
// as JSON with a "format" field, which is what a project's Analysis entry holds and its view draws
// (analysis_views.hpp). No Qt here: the docks build the tasks, the window runs them as jobs.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ident/data_diagnosis.hpp"
#include "io/time_series.hpp"
#include "jobs/cancellation.hpp"
#include "jobs/thread_pool.hpp"
#include "lti/state_space.hpp"
#include "mu/appendix_c.hpp"
#include "mu/block_structure.hpp"
#include "uncertainty/magnitude_data.hpp"
#include "uncertainty/weight_fit.hpp"
#include "validate/monte_carlo.hpp"

namespace ambstudio::gui {

// ---- μ (`ambstudio-cli mu`, sweep form) ----

struct MuTask {
  bool appendix_c = true;  ///< the bundled study of appendix C; else `model` with `blocks`
  std::shared_ptr<const lti::StateSpace> model;       ///< M, or a generalized plant closed with `controller`
  std::shared_ptr<const lti::StateSpace> controller;  ///< closed on the plant's last channels (lower LFT); may be null
  std::string blocks;                                 ///< block structure text (mu::BlockStructure::parse)
  std::string source;                                 ///< what the model is, for the result ("plant.json")
  int grid = 1000;
  double fmin_hz = 0, fmax_hz = 0;  ///< 0: the engine's defaults (appendix C: 1e-4 … 0.5 Hz)
  bool refine = true;
  double dither = 0;  ///< mu::LowerBoundOptions::dither, `mu --dither` (0: off)
};

/// The N11 system and block structure of a task, as the CLI forms them; InvalidInput naming the blocks or the
/// model when the structure does not parse or does not fit.
struct MuProblem {
  lti::StateSpace M = lti::StateSpace::gain(Eigen::MatrixXd::Zero(1, 1));
  mu::BlockStructure blocks;
  std::optional<mu::ParametricStudy> study;
};
MuProblem mu_problem(const MuTask& task);

/// mu::sweep_json of the sweep (format ambstudio.mu/1) with the exact real-parameter margin when there are at
/// most two real blocks, plus "source" and, for the study, "benchmark" and "margin_text".
nlohmann::json run_mu(const MuTask& task, const jobs::ProgressCallback& progress, const jobs::CancellationToken& cancel);

// ---- uncertainty weights (`ambstudio-cli weights`, both fitters as `figure weights`) ----

inline constexpr const char* kWeightStudyFormat = "ambstudio.weight-study/1";

struct WeightsTask {
  std::string etfe;  ///< the file the data came from
  std::shared_ptr<const uncertainty::MagnitudeData> data;
  std::vector<uncertainty::WeightFitMethod> methods;  ///< fitted in this order, at least one
  uncertainty::WeightFitOptions options;              ///< method is taken from `methods`
};

/// {format ambstudio.weight-study/1, etfe, frequency_hz, magnitude, peaks, tol_db, fits: [the weights summary
/// of each fit (uncertainty::weight_fit_to_json)]}: everything a view needs to redraw. Cancellation is checked
/// between the fits.
nlohmann::json run_weights(const WeightsTask& task, const jobs::CancellationToken& cancel);

/// A weight study read back, with checks (InvalidInput naming the field).
struct WeightStudy {
  std::string etfe;
  uncertainty::MagnitudeData data;
  int peaks = 12;
  double tol_db = 3;
  struct Fit {
    std::string method;
    int order_num = 0, order_den = 0;
    double max_under_db = 0, max_over_db = 0;
    bool within_tolerance = false;
    lti::ZeroPoleGain weight;
  };
  std::vector<Fit> fits;
};
WeightStudy read_weight_study(const nlohmann::json& j, const std::string& where);

// ---- Monte Carlo (`ambstudio-cli montecarlo`) ----

struct MonteCarloTask {
  bool lti = true;
  validate::LtiStudy lti_study;
  validate::NonlinearStudy nonlinear;
  std::int64_t trials = 100;
  std::uint64_t seed = 1;
};

/// The study run in consecutive shards of itself (validate::Shard, the same seeds as one run) and merged
/// (validate::merge_shards, identical to the whole study's result), so that `progress` carries the running
/// estimate and its 95 % interval after each part: "p = 0.12 (3 of 25 trials), 95 % [0.025, 0.31]".
/// `running` (optional) gets the same estimate structured, within parts too: the whole study's first n
/// trials in index order (the parts done and the running part's MonteCarloOptions::running), on the job's
/// thread; its last call has every trial. Returns validate::result_to_json (format ambstudio.montecarlo/1).
nlohmann::json run_montecarlo(const MonteCarloTask& task, jobs::ThreadPool& pool,
                              const jobs::ProgressCallback& progress, const jobs::CancellationToken& cancel,
                              const validate::EstimateCallback& running = {});
/// The running-estimate text of `progress` for an estimate.
std::string estimate_text(const validate::ProbabilityEstimate& e);

// ---- "Is this data LTI?" (`ambstudio-cli diagnose`, section 3.1) ----

struct DiagnosisTask {
  std::shared_ptr<const io::TimeSeries> record;  ///< a data set's or a simulation's record
  std::string data_name;
  std::vector<std::string> inputs, outputs;
  std::shared_ptr<const lti::StateSpace> model;  ///< null: an N4SID model is fitted to the first part
  std::string model_name;
  ident::DiagnosisOptions options;               ///< its progress and cancel are the job's
};

/// ident::diagnosis_to_json (format ambstudio.diagnosis/1) plus "data" and "model_file" (the model's name, or
/// null), as `ambstudio-cli diagnose` prints it. InvalidInput naming the signal or option, as the command.
nlohmann::json run_diagnosis(const DiagnosisTask& task, const jobs::ProgressCallback& progress,
                             const jobs::CancellationToken& cancel);

// ---- all of them ----

/// Checks that `result` is one of the formats above and reads as its view needs (what a project file's
/// Analysis entry must pass); InvalidInput naming `where` and the field.
void check_analysis_result(const nlohmann::json& result, const std::string& where);

/// What the Properties panel shows of a result: its summary without the per-point and per-trial arrays.
nlohmann::json analysis_properties(const nlohmann::json& result);

}  // namespace ambstudio::gui
