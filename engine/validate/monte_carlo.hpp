#pragma once
// Monte Carlo validation of a stability margin (reference section 4.5, sections 5.2.1–5.2.4, table 5.1):
// the probability that uniformly drawn perturbations destabilize the loop, with its exact 95 %
// Clopper–Pearson interval. Two forms:
//  - LTI: a state-space model M whose first inputs and outputs are the uncertainty channels (w = Δ z),
//    with real scalar blocks Δ = diag(δ_1 I_K1, δ_2 I_K2, …) (mu::BlockStructure, "r1,r2"); each trial draws
//    δ_k ~ U[−scale, scale] and checks the poles of F_u(M, Δ): Stengel and Ray's stochastic robustness
//    (reference section 2.3), whose probability of instability needs no test signal.
//  - Nonlinear: the AMB simulator (engine/amb) with system parameters drawn uniformly in nominal·(1 ± P)
//    (parameter_variation.hpp); a trial is unstable when the rotor delevitates, i.e. reaches the retainer
//    clearance, within the run (section 4.5: "delevitation per definition occurs when the rotor position
//    exceeds the inner diameter of the retainer bearing").
// Trial i draws from its own seed jobs::task_seed(seed, i) alone, so its draw and outcome do not depend on
// the thread count, on the shard that runs it or on the other trials: shards merge into exactly the result
// of the whole study (monte_carlo_json.hpp, merge_shards).
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "amb/simulation_request.hpp"
#include "jobs/cancellation.hpp"
#include "jobs/thread_pool.hpp"
#include "lti/state_space.hpp"
#include "mu/block_structure.hpp"
#include "stats/binomial_interval.hpp"
#include "validate/parameter_variation.hpp"
#include "validate/shard.hpp"

namespace ambstudio::validate {

enum class StudyForm { Lti, Nonlinear };

/// A quantity each trial draws, uniformly in [low, high): value = low + (high − low)·u with
/// u = trial_uniform(trial seed, its position in the list).
struct DrawnParameter {
  std::string name;  ///< the system key (nonlinear) or "delta1", "delta2", … (LTI, one per block)
  std::string unit;  ///< SI unit of the system key; "1" for a δ
  double nominal = 0;
  double low = 0, high = 0;
};

/// What defines a study's trials: equal for every shard of one study (merge_shards compares it).
struct StudyDescription {
  StudyForm form = StudyForm::Lti;
  std::uint64_t trials = 0;  ///< N, the whole study's
  std::uint64_t seed = 0;
  std::vector<DrawnParameter> parameters;
  /// The rest, as written to the result file: LTI {model, blocks, scale, model_digest}; nonlinear {request
  /// (amb::to_json of the nominal trial's SimulationRequest), vary, inputs_digest}. A digest is FNV-1a 64 of
  /// what the trials read (the model file's canonical JSON; the nominal system's values, its controller model
  /// and the excitation's samples), so that shards run from files that differ are not merged.
  nlohmann::json inputs;
};

enum class TrialOutcome {
  Stable,       ///< LTI: every pole of F_u(M, Δ) strictly inside the stability region
  Unstable,     ///< LTI: a pole on or beyond the boundary
  IllPosed,     ///< LTI: I − M₁₁(∞)Δ singular, the loop has no solution (counted as unstable)
  Levitated,    ///< nonlinear: the rotor stayed within the retainer clearance for the whole run
  Delevitated,  ///< nonlinear: it reached the clearance (counted as unstable)
};
bool counts_as_unstable(TrialOutcome outcome);
const char* outcome_name(TrialOutcome outcome);  ///< "stable", "unstable", "ill_posed", "levitated", "delevitated"

struct Trial {
  std::uint64_t index = 0;
  std::uint64_t seed = 0;    ///< jobs::task_seed(study seed, index): the draws and the simulator's noise
  std::vector<double> draw;  ///< one value per DrawnParameter, in their order
  TrialOutcome outcome = TrialOutcome::Stable;
  /// LTI: max Re(p) (continuous) or max |p| (discrete) of F_u(M, Δ); none when ill-posed or without states.
  std::optional<double> spectral_abscissa;
  std::optional<double> delevitation_time_s;  ///< nonlinear: the simulator's contact time
  double max_radial_m = 0;                    ///< nonlinear: largest |(x, y)| at the recorded samples
};

/// The p̂ = k/n of a set of trials and its exact interval (stats::clopper_pearson at 95 %).
struct ProbabilityEstimate {
  std::uint64_t trials = 0;
  std::uint64_t unstable = 0;  ///< unstable, ill-posed or delevitated trials
  double p = 0;
  stats::BinomialInterval ci95;
};
ProbabilityEstimate estimate(const std::vector<Trial>& trials);
/// The same from counts: p̂ = unstable/trials and stats::clopper_pearson(unstable, trials) at 95 %; for no
/// trials p̂ = 0 and the interval [0, 1] (nothing is known yet). unstable ≤ trials.
ProbabilityEstimate estimate_of_counts(std::uint64_t trials, std::uint64_t unstable);

/// Receives a running estimate while a study runs (MonteCarloOptions::running).
using EstimateCallback = std::function<void(const ProbabilityEstimate&)>;

struct MonteCarloResult {
  StudyDescription study;
  Shard shard;                ///< the part of the study's trials held here (1/1: all)
  std::vector<Trial> trials;  ///< ascending index: the shard's range, every trial of it
  ProbabilityEstimate estimate;  ///< over `trials`
  double wall_s = 0;          ///< how long the run took (not part of the result file)
};

struct MonteCarloOptions {
  std::int64_t trials = 100;   ///< N (the reference's nonlinear studies: 100), 1 … kMaxTrials
  std::uint64_t seed = 1;
  Shard shard;                 ///< which of the N trials this run computes (default: all)
  jobs::ProgressCallback progress;  ///< fraction of this run's trials done (serialized; a worker thread)
  jobs::CancellationToken cancel;
  /// The running estimate while the run goes on, for a live plot; none by default. It is p̂ and its interval
  /// over the run's first n trials in index order (estimate_of_counts), reported when n reaches a power of two
  /// or ⌊100 n/N⌋ a new value (N the run's trials): log-spaced over the first trials, where the estimate
  /// moves most, then a percent apart; at most 101 + log₂N + 1 times. The last report has all N and equals the
  /// result's estimate. Index order, not finishing order, because quick trials (an ill-posed loop, an early
  /// delevitation) finish first and would bias the estimate; so every value reported is the one
  /// running_estimate gives at that n, and a cancelled run's last value is that of a study of n trials with
  /// the same seed. The counts are this run's (its shard's), not the whole study's. Serialized, on a worker
  /// thread. LTI: as trials finish; nonlinear: after each batch of up to 64 simulations (the batch runner
  /// returns their outcomes together).
  EstimateCallback running;
};

struct LtiStudy {
  std::string model_file;     ///< where the model came from (recorded in the result)
  lti::StateSpace model = lti::StateSpace::gain(Eigen::MatrixXd::Zero(1, 1));  ///< M
  mu::BlockStructure blocks;  ///< real blocks rK only, on M's first inputs (w) and outputs (z)
  double scale = 1;           ///< δ_k ~ U[−scale, scale] (> 0; 1 = the normalized uncertainty of M)
};

/// Throws InvalidInput (a complex or full block, blocks larger than M's channels, trials out of range,
/// a shard beyond the trials, scale not finite > 0) before any trial, Cancelled if cancelled.
MonteCarloResult run_lti_monte_carlo(const LtiStudy& study, const MonteCarloOptions& options, jobs::ThreadPool& pool);

struct NonlinearStudy {
  /// One trial at the nominal parameters: system, --set overrides, excitation, duration, injection point and
  /// axis, … (its `signals` are replaced by y alone: the trial needs only the summary, whose largest radial
  /// excursion the simulator takes from the state, and fewer recorded signals cost less). Its seed seeds the
  /// excitation, the same for every trial; each trial's simulator (sensor noise) takes the trial's seed.
  amb::SimulationRequest trial;
  std::vector<ParameterVariation> vary;  ///< at least one
};

/// Throws InvalidInput before any trial for an invalid request, a varied key whose nominal value is 0 (no
/// relative variation), a PID gain varied on a system with a state-space controller, or a range end the
/// system refuses (amb::validate); Cancelled if cancelled; NumericalFailure if a simulation fails, naming
/// the trial. A DCM self-sensing system is calibrated once, on its nominal parameters: the estimator is
/// tuned to the nominal bearing and sees the perturbed one, as a real one would.
MonteCarloResult run_nonlinear_monte_carlo(const NonlinearStudy& study, const MonteCarloOptions& options,
                                           jobs::ThreadPool& pool);

/// The draws of the trial with this seed: parameter j at low_j + (high_j − low_j)·trial_uniform(seed, j).
std::vector<double> draw_parameters(const std::vector<DrawnParameter>& parameters, std::uint64_t trial_seed);

/// The running estimate over the first n trials (index order), for at most `max_points` values of n spread
/// evenly over 1 … trials.size() (the last always included): how p̂ and its interval settle.
std::vector<ProbabilityEstimate> running_estimate(const std::vector<Trial>& trials, std::size_t max_points = 500);

}  // namespace ambstudio::validate
