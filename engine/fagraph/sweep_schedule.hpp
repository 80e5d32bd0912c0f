#pragma once
// The probing sweep of the frequency-amplitude graph (reference sections 3.2.2–3.2.3, figure 3.8): a
// constant-amplitude sine whose frequency rises by a bounded increment every period, so that a sweep to a
// lower maximum frequency (step 7) is the same schedule cut short. Why one period per step and not a fixed
// rate in Hz/s: engine/fagraph/README.md ("Sweeps").
#include <vector>

#include "signals/excitation.hpp"

namespace ambstudio::fagraph {

struct SweepOptions {
  double f_min_hz = 5.0;           ///< first step's frequency
  double f_max_hz = 600.0;         ///< no step above it
  double step_hz = 2.0;            ///< frequency increment from one period to the next at high frequencies (figure 3.8)
  /// Increment relative to the frequency at low frequencies, where a period is long: the increment is
  /// 1 / (1/step_hz + 1/(relative_step · f)), geometric well below step_hz / relative_step, step_hz well
  /// above, with no kink between (a kink shows in the second differences of step 6).
  double relative_step = 0.1;
  double settle_s = 0.1;           ///< no excitation first, while the loop settles under gravity
  int lead_in_periods = 2;         ///< periods at f_min before the sweep proper, not analysed (its start transient)
  double sample_rate_hz = 10000.0; ///< of the generated excitation (held between samples by the simulator)
};

/// Step k holds f_k = f_{k−1} + increment(f_{k−1}) (see relative_step) for one whole period (step 0 for 1 + lead_in_periods), so that every
/// step starts at phase zero: the excitation over each period is a full sine, whose mean an LTI system
/// passes as its bias, and the phase is continuous. The schedule does not depend on f_max.
class SweepSchedule {
 public:
  /// Throws InvalidInput naming the field for non-finite or non-positive values, or f_max < f_min.
  explicit SweepSchedule(const SweepOptions& options);

  const SweepOptions& options() const { return options_; }
  const std::vector<double>& step_frequencies_hz() const { return frequency_; }
  /// Start of step k in seconds from the start of the run (settle included); start(steps) = end of sweep.
  double step_start_s(std::size_t k) const { return start_[k]; }
  double duration_s() const { return start_.back(); }
  /// End of the lead-in: where the analysis of the response starts.
  double analysis_start_s() const { return options_.settle_s + options_.lead_in_periods / options_.f_min_hz; }
  /// The instantaneous frequency at time t: 0 while settling, f_k during step k, the last step's after.
  double frequency_at(double t) const;
  /// The sweep with this peak amplitude at sample_rate_hz, from t = 0 to duration_s().
  signals::Excitation excitation(double amplitude) const;
  /// The same schedule with no step above f_max_hz: a prefix of this one.
  SweepSchedule truncated(double f_max_hz) const;

 private:
  SweepOptions options_;
  std::vector<double> frequency_;
  std::vector<double> start_;  ///< steps + 1 instants
};

}  // namespace ambstudio::fagraph
