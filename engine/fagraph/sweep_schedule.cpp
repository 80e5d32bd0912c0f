#include "fagraph/sweep_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::fagraph {
namespace {

void require_positive(double v, const char* field) {
  require(std::isfinite(v) && v > 0, field, "must be a finite number > 0 (got " + format_number(v) + ")");
}

}  // namespace

SweepSchedule::SweepSchedule(const SweepOptions& o) : options_(o) {
  require_positive(o.f_min_hz, "fmin");
  require_positive(o.f_max_hz, "fmax");
  require(o.f_max_hz >= o.f_min_hz, "fmax", "must not be below fmin");
  require_positive(o.step_hz, "step");
  require(o.lead_in_periods >= 0 && o.lead_in_periods <= 1000, "lead_in_periods", "must lie in 0 … 1000");
  require(std::isfinite(o.settle_s) && o.settle_s >= 0, "settle", "must be a finite number >= 0");
  require_positive(o.sample_rate_hz, "sample_rate");
  require_positive(o.relative_step, "relative_step");
  start_.push_back(o.settle_s);
  // f_max is compared with a relative margin so that a truncation at a step's own frequency keeps it.
  for (double f = o.f_min_hz; f <= o.f_max_hz * (1 + 1e-12); f += 1 / (1 / o.step_hz + 1 / (o.relative_step * f))) {
    require(frequency_.size() < 1000000, "step", "gives more than a million steps between fmin and fmax");
    const double periods = frequency_.empty() ? 1.0 + o.lead_in_periods : 1.0;
    frequency_.push_back(f);
    start_.push_back(start_.back() + periods / f);
  }
  require(duration_s() * o.sample_rate_hz <= signals::kMaxExcitationSamples, "fmax",
          "makes a sweep longer than the excitation limit");
}

double SweepSchedule::frequency_at(double t) const {
  if (t < start_.front()) return 0.0;
  const auto it = std::upper_bound(start_.begin(), start_.end() - 1, t);
  return frequency_[std::size_t(it - start_.begin()) - 1];
}

signals::Excitation SweepSchedule::excitation(double amplitude) const {
  require(std::isfinite(amplitude) && amplitude > 0, "amplitude",
          "must be a finite number > 0 (got " + format_number(amplitude) + ")");
  const double fs = options_.sample_rate_hz;
  const auto n = Eigen::Index(std::ceil(duration_s() * fs));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::size_t k = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = double(i) / fs;
    if (t < start_.front()) continue;
    while (k + 1 < frequency_.size() && t >= start_[k + 1]) ++k;
    // Phase from the step's own start: every step begins at phase zero (whole periods per step).
    x(i) = amplitude * std::sin(2 * std::numbers::pi * frequency_[k] * (t - start_[k]));
  }
  signals::Excitation e;
  e.values = x;
  e.sample_rate_hz = fs;
  e.frequencies_hz = frequency_;
  e.crest_factor = signals::crest_factor(x);
  std::ostringstream d;
  d << "stepped sine sweep, " << frequency_.size() << " steps of " << options_.step_hz << " Hz from "
    << frequency_.front() << " to " << frequency_.back() << " Hz, one period each";
  e.description = d.str();
  return e;
}

SweepSchedule SweepSchedule::truncated(double f_max_hz) const {
  SweepOptions o = options_;
  o.f_max_hz = std::max(o.f_min_hz, std::min(o.f_max_hz, f_max_hz));
  return SweepSchedule(o);
}

}  // namespace ambstudio::fagraph
