#include "validate/monte_carlo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string_view>

#include "amb/batch_runner.hpp"
#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "io/model_file.hpp"
#include "lti/analysis.hpp"
#include "lti/interconnect.hpp"

namespace ambstudio::validate {
namespace {

using Clock = std::chrono::steady_clock;

// FNV-1a 64 of what a study's trials read, so that shards run on inputs that differ are not merged.
class Digest {
 public:
  void add(std::string_view bytes) {
    for (const char c : bytes) hash_ = (hash_ ^ std::uint8_t(c)) * 0x100000001b3ull;
  }
  void add(const double* values, std::size_t count) {
    add(std::string_view(reinterpret_cast<const char*>(values), count * sizeof(double)));
  }
  std::string text() const {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "fnv1a64:%016llx", static_cast<unsigned long long>(hash_));
    return buffer;
  }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

// Progress in whole percent of this run's trials: a study of 10⁶ LTI trials calls back 100 times, not 10⁶.
class ProgressReport {
 public:
  ProgressReport(const jobs::ProgressCallback& callback, std::size_t total) : callback_(callback), total_(total) {}
  /// `done` trials of the run finished (serialized by the caller).
  void at(std::size_t done) {
    const long percent = long(100 * done / std::max<std::size_t>(total_, 1));
    if (!callback_ || percent == last_) return;
    last_ = percent;
    callback_(double(done) / double(total_), "Monte Carlo");
  }

 private:
  const jobs::ProgressCallback& callback_;
  std::size_t total_;
  long last_ = -1;
};

// The running estimate over the longest run of finished trials from the run's first (index order), reported
// when it reaches a new whole percent of the run or a power of two (MonteCarloOptions::running).
class RunningReport {
 public:
  RunningReport(const EstimateCallback& callback, std::size_t total)
      : callback_(callback), total_(total), state_(callback ? total : 0, kPending) {}
  /// Trial `k` of the run (0-based) finished; report() tells (both serialized by the caller).
  void finished(std::size_t k, bool unstable) {
    if (callback_) state_[k] = unstable ? kUnstable : kHeld;
  }
  void report() {
    if (!callback_) return;
    while (prefix_ < total_ && state_[prefix_] != kPending) unstable_ += state_[prefix_++] == kUnstable;
    const long percent = long(100 * prefix_ / total_);
    if (prefix_ == 0 || (percent == last_ && prefix_ < next_power_)) return;
    last_ = percent;
    while (next_power_ <= prefix_) next_power_ *= 2;
    callback_(estimate_of_counts(prefix_, unstable_));
  }

 private:
  static constexpr unsigned char kPending = 0, kHeld = 1, kUnstable = 2;
  const EstimateCallback& callback_;
  std::size_t total_;
  std::vector<unsigned char> state_;  ///< per trial of the run, only with a callback
  std::size_t prefix_ = 0;            ///< trials 0 … prefix_ − 1 have finished
  std::uint64_t unstable_ = 0;        ///< among them
  long last_ = -1;
  std::size_t next_power_ = 1;  ///< the smallest power of two above the last reported prefix
};

void require_trials(const MonteCarloOptions& o) {
  std::string range = "must lie in 1 … ";
  range += std::to_string(kMaxTrials);
  range += " (every trial is kept in the result), got ";
  range += std::to_string(o.trials);
  require(o.trials >= 1 && std::uint64_t(o.trials) <= kMaxTrials, "--trials", range);
  require(o.shard.index >= 1 && o.shard.index <= o.shard.count, "--shard '" + o.shard.text() + "'",
          "the shard K must lie in 1 … N");
  require_shard_fits(o.shard, std::uint64_t(o.trials));
}

Trial new_trial(const MonteCarloOptions& o, const std::vector<DrawnParameter>& parameters, std::uint64_t index) {
  Trial t;
  t.index = index;
  t.seed = jobs::task_seed(o.seed, index);
  t.draw = draw_parameters(parameters, t.seed);
  return t;
}

MonteCarloResult finished(StudyDescription study, const MonteCarloOptions& o, std::vector<Trial> trials,
                          Clock::time_point started) {
  MonteCarloResult r;
  r.study = std::move(study);
  r.shard = o.shard;
  r.trials = std::move(trials);
  r.estimate = estimate(r.trials);
  r.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  return r;
}

// ------------------------------------------------------------------------------------------------- LTI
void require_lti_study(const LtiStudy& s) {
  const mu::BlockStructure& b = s.blocks;
  for (int k = 0; k < b.size(); ++k) {
    std::string where = "--blocks item ";
    where += std::to_string(k + 1);
    where += " '" + b.blocks()[std::size_t(k)].text() + "'";
    require(b.blocks()[std::size_t(k)].is_real(), where,
            "the Monte Carlo draws real parameters δ ∈ [−scale, scale]: expected a real block rK");
  }
  std::string fit = "the blocks " + b.text() + " close the first ";
  fit += std::to_string(b.delta_outputs());
  fit += " inputs (w = Δ z) and the first ";
  fit += std::to_string(b.delta_inputs());
  fit += " outputs (z) of the model; it has ";
  fit += std::to_string(s.model.num_inputs());
  fit += " inputs and ";
  fit += std::to_string(s.model.num_outputs());
  fit += " outputs";
  require(b.delta_outputs() <= s.model.num_inputs() && b.delta_inputs() <= s.model.num_outputs(),
          s.model_file.empty() ? "model" : s.model_file, fit);
  require(std::isfinite(s.scale) && s.scale > 0, "--scale", "must be a finite number > 0, got " + format_number(s.scale));
}

StudyDescription lti_description(const LtiStudy& s, const MonteCarloOptions& o) {
  StudyDescription d;
  d.form = StudyForm::Lti;
  d.trials = std::uint64_t(o.trials);
  d.seed = o.seed;
  for (int k = 0; k < s.blocks.size(); ++k) {
    std::string name = "delta";
    name += std::to_string(k + 1);
    d.parameters.push_back({name, "1", 0.0, -s.scale, s.scale});
  }
  Digest digest;
  digest.add(io::model_to_json(s.model));
  d.inputs = {{"model", s.model_file}, {"blocks", s.blocks.text()}, {"scale", s.scale}, {"model_digest", digest.text()}};
  return d;
}

void run_lti_trial(const LtiStudy& s, Trial& t) {
  const mu::BlockStructure& b = s.blocks;
  Eigen::MatrixXd delta = Eigen::MatrixXd::Zero(b.delta_outputs(), b.delta_inputs());
  for (int k = 0; k < b.size(); ++k)
    for (int r = 0; r < b.blocks()[std::size_t(k)].outputs; ++r)
      delta(b.output_offset(k) + r, b.input_offset(k) + r) = t.draw[std::size_t(k)];
  std::optional<lti::StateSpace> closed;
  try {
    closed = lti::lft_upper(s.model, lti::StateSpace::gain(delta, s.model.Ts()));
  } catch (const NumericalFailure&) {  // I − D₁₁Δ singular: no closed loop
    t.outcome = TrialOutcome::IllPosed;
    return;
  }
  t.outcome = lti::is_stable(*closed) ? TrialOutcome::Stable : TrialOutcome::Unstable;
  if (closed->num_states() > 0) t.spectral_abscissa = lti::spectral_abscissa(*closed);
}

// ------------------------------------------------------------------------------------------- nonlinear
bool is_pid_gain(const std::string& key) { return key == "kp" || key == "ki" || key == "kd"; }

std::string unit_of(const std::string& key) {
  for (const auto& info : amb::parameter_catalogue())
    if (info.key == key) return info.unit;
  return "";
}

std::vector<DrawnParameter> nonlinear_parameters(const NonlinearStudy& s, const amb::SystemParameters& nominal) {
  require(!s.vary.empty(), "--vary", "expected at least one parameter to vary (KEY=±P%)");
  std::vector<DrawnParameter> parameters;
  for (const ParameterVariation& v : s.vary) {
    const std::string where = "--vary " + v.key;
    require(!is_pid_gain(v.key) || nominal.controller == "pid", where,
            "the system's position controller is the state-space model '" + nominal.controller +
                "', which the PID gains kp, ki, kd do not change");
    const double p0 = amb::number_value(nominal, v.key);
    require(p0 != 0, where,
            "its nominal value in system '" + nominal.name + "' is 0 " + unit_of(v.key) +
                ", which a relative variation leaves at 0");
    const double a = p0 * (1 - v.relative), b = p0 * (1 + v.relative);
    DrawnParameter d{v.key, unit_of(v.key), p0, std::min(a, b), std::max(a, b)};
    for (const double end : {d.low, d.high}) {
      amb::SystemParameters p = nominal;
      amb::set_number_value(p, v.key, end);
      amb::validate(p, where + " = " + format_number(end) + (d.unit == "1" ? "" : " " + d.unit) + " (an end of its range)");
    }
    parameters.push_back(d);
  }
  return parameters;
}

std::string inputs_digest(const amb::PreparedSimulation& nominal) {
  Digest digest;
  for (const auto& info : amb::parameter_catalogue()) {
    const nlohmann::json value = info.is_switch ? nlohmann::json(amb::switch_value(nominal.system, info.key))
                                                : nlohmann::json(amb::number_value(nominal.system, info.key));
    digest.add(info.key + "=" + value.dump() + "\n");
  }
  digest.add("controller=" + nominal.system.controller + "\n");
  if (nominal.system.controller != "pid") digest.add(io::model_to_json(io::read_model(nominal.system.controller)));
  const Eigen::MatrixXd& u = nominal.options.injection;
  digest.add(std::to_string(u.rows()) + "x" + std::to_string(u.cols()) + "@" + nlohmann::json(nominal.options.injection_rate_hz).dump());
  digest.add(u.data(), std::size_t(u.size()));
  return digest.text();
}

nlohmann::json variations_json(const std::vector<ParameterVariation>& vary) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& v : vary) j.push_back({{"key", v.key}, {"relative", v.relative}});
  return j;
}

// The trials [first, first + count) of `trials` on the batch runner, each with its own system and simulator
// seed; the `first` trials before them are done.
void run_chunk(const amb::PreparedSimulation& nominal, const std::vector<DrawnParameter>& parameters,
               const MonteCarloOptions& o, jobs::ThreadPool& pool, std::vector<Trial>& trials, std::size_t first,
               std::size_t count, ProgressReport& progress) {
  std::vector<amb::SimulationJob> jobs;
  for (std::size_t k = first; k < first + count; ++k) {
    amb::SimulationJob job{nominal.system, nominal.options};
    std::string where = "trial ";
    where += std::to_string(trials[k].index);
    for (std::size_t j = 0; j < parameters.size(); ++j) {
      amb::set_number_value(job.system, parameters[j].name, trials[k].draw[j]);
      where += j == 0 ? " (" : ", ";
      where += parameters[j].name + " = " + format_number(trials[k].draw[j], 8);
    }
    amb::validate(job.system, where + ")");
    job.options.seed = trials[k].seed;
    jobs.push_back(std::move(job));
  }
  amb::BatchRunOptions batch;
  batch.batch.cancel = o.cancel;
  batch.batch.label = "Monte Carlo";
  batch.batch.progress = [&](double fraction, const std::string&) {
    progress.at(first + std::size_t(std::lround(fraction * double(count))));
  };
  std::vector<amb::SimulationJobResult> results;
  try {
    results = amb::run_simulations(jobs, pool, batch);
  } catch (const NumericalFailure& e) {
    std::string which = "Monte Carlo trials ";
    which += std::to_string(trials[first].index);
    which += " … ";
    which += std::to_string(trials[first + count - 1].index);
    throw NumericalFailure(which + ": " + e.what());
  }
  for (std::size_t k = 0; k < count; ++k) {
    const amb::SimulationSummary& summary = results[k].summary;
    Trial& t = trials[first + k];
    t.outcome = summary.levitated ? TrialOutcome::Levitated : TrialOutcome::Delevitated;
    if (!summary.levitated) t.delevitation_time_s = summary.delevitation_time;
    t.max_radial_m = summary.max_radial_m;
  }
}

// Trials per call of the batch runner: enough to keep every thread busy, few enough that the jobs' copies
// of the excitation stay small (64 × 80 kB for one second at 10 kHz).
constexpr std::size_t kChunk = 64;

}  // namespace

bool counts_as_unstable(TrialOutcome outcome) {
  return outcome == TrialOutcome::Unstable || outcome == TrialOutcome::IllPosed || outcome == TrialOutcome::Delevitated;
}

const char* outcome_name(TrialOutcome outcome) {
  switch (outcome) {
    case TrialOutcome::Stable: return "stable";
    case TrialOutcome::Unstable: return "unstable";
    case TrialOutcome::IllPosed: return "ill_posed";
    case TrialOutcome::Levitated: return "levitated";
    case TrialOutcome::Delevitated: return "delevitated";
  }
  return "";
}

ProbabilityEstimate estimate(const std::vector<Trial>& trials) {
  std::uint64_t unstable = 0;
  for (const Trial& t : trials) unstable += counts_as_unstable(t.outcome);
  return estimate_of_counts(trials.size(), unstable);
}

ProbabilityEstimate estimate_of_counts(std::uint64_t trials, std::uint64_t unstable) {
  ProbabilityEstimate e;
  e.trials = trials;
  e.unstable = unstable;
  if (trials > 0) {
    e.p = double(unstable) / double(trials);
    e.ci95 = stats::clopper_pearson((long long)unstable, (long long)trials);
  }
  return e;
}

std::vector<double> draw_parameters(const std::vector<DrawnParameter>& parameters, std::uint64_t trial_seed) {
  std::vector<double> draw;
  for (std::size_t j = 0; j < parameters.size(); ++j)
    draw.push_back(parameters[j].low + (parameters[j].high - parameters[j].low) * trial_uniform(trial_seed, j));
  return draw;
}

std::vector<ProbabilityEstimate> running_estimate(const std::vector<Trial>& trials, std::size_t max_points) {
  const std::size_t n = trials.size(), points = std::min(n, std::max<std::size_t>(max_points, 1));
  std::vector<ProbabilityEstimate> out;
  std::uint64_t unstable = 0;
  std::size_t next = 1;  // the j-th point is at n = ⌈j·N/points⌉
  for (std::size_t i = 0, j = 1; i < n; ++i) {
    unstable += counts_as_unstable(trials[i].outcome);
    if (i + 1 < next) continue;
    out.push_back(estimate_of_counts(i + 1, unstable));
    ++j;
    next = (j * n + points - 1) / points;
  }
  return out;
}

MonteCarloResult run_lti_monte_carlo(const LtiStudy& study, const MonteCarloOptions& options, jobs::ThreadPool& pool) {
  const auto started = Clock::now();
  require_trials(options);
  require_lti_study(study);
  StudyDescription description = lti_description(study, options);
  const std::uint64_t trials_n = std::uint64_t(options.trials);
  const std::uint64_t first = options.shard.first_trial(trials_n), end = options.shard.end_trial(trials_n);
  jobs::BatchOptions batch;
  batch.cancel = options.cancel;
  batch.label = "Monte Carlo";
  std::mutex report;
  std::size_t done = 0;
  ProgressReport progress(options.progress, std::size_t(end - first));
  RunningReport running(options.running, std::size_t(end - first));
  std::vector<Trial> trials = pool.map(
      std::size_t(end - first),
      [&](std::size_t k) {
        Trial t = new_trial(options, description.parameters, first + k);
        run_lti_trial(study, t);
        const std::lock_guard lock(report);
        progress.at(++done);
        running.finished(k, counts_as_unstable(t.outcome));
        running.report();
        return t;
      },
      batch);
  return finished(std::move(description), options, std::move(trials), started);
}

MonteCarloResult run_nonlinear_monte_carlo(const NonlinearStudy& study, const MonteCarloOptions& options,
                                           jobs::ThreadPool& pool) {
  const auto started = Clock::now();
  require_trials(options);
  amb::SimulationRequest request = study.trial;
  request.signals = {"y"};
  amb::PreparedSimulation nominal = amb::prepare(request);
  StudyDescription description;
  description.form = StudyForm::Nonlinear;
  description.trials = std::uint64_t(options.trials);
  description.seed = options.seed;
  description.parameters = nonlinear_parameters(study, nominal.system);
  description.inputs = {{"request", amb::to_json(request)},
                        {"vary", variations_json(study.vary)},
                        {"inputs_digest", inputs_digest(nominal)}};
  if (nominal.system.dcm_self_sensing) nominal.options.dcm = amb::calibrate_dcm(nominal.system);
  const std::uint64_t trials_n = std::uint64_t(options.trials);
  const std::uint64_t first = options.shard.first_trial(trials_n), end = options.shard.end_trial(trials_n);
  std::vector<Trial> trials;
  for (std::uint64_t i = first; i < end; ++i) trials.push_back(new_trial(options, description.parameters, i));
  ProgressReport progress(options.progress, trials.size());
  RunningReport running(options.running, trials.size());
  for (std::size_t k = 0; k < trials.size(); k += kChunk) {
    options.cancel.throw_if_cancelled();
    const std::size_t count = std::min(kChunk, trials.size() - k);
    run_chunk(nominal, description.parameters, options, pool, trials, k, count, progress);
    // The batch runner hands back the chunk's outcomes together, so the running estimate moves a chunk at a time.
    for (std::size_t j = k; j < k + count; ++j) running.finished(j, counts_as_unstable(trials[j].outcome));
    running.report();
  }
  return finished(std::move(description), options, std::move(trials), started);
}

}  // namespace ambstudio::validate
