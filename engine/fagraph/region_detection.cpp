#include "fagraph/region_detection.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.hpp"

namespace ambstudio::fagraph {
namespace {

using Index = std::size_t;

void validate(const RegionTrace& tr) {
  const Index n = tr.time_s.size();
  require(n >= 3, "trace.time_s", "needs at least three samples");
  require(tr.y_m.size() == n, "trace.y_m", "must have as many samples as time_s");
  require(tr.frequency_hz.size() == n, "trace.frequency_hz", "must have as many samples as time_s");
  require(tr.radial_m.empty() || tr.radial_m.size() == n, "trace.radial_m", "must be empty or as long as time_s");
  for (Index i = 0; i < n; ++i) {
    require(std::isfinite(tr.time_s[i]) && (i == 0 || tr.time_s[i] > tr.time_s[i - 1]), "trace.time_s",
            "must be finite and strictly increasing (sample " + std::to_string(i) + ")");
    require(std::isfinite(tr.y_m[i]), "trace.y_m", "sample " + std::to_string(i) + " is not finite");
    require(std::isfinite(tr.frequency_hz[i]), "trace.frequency_hz", "sample " + std::to_string(i) + " is not finite");
    require(tr.radial_m.empty() || std::isfinite(tr.radial_m[i]), "trace.radial_m",
            "sample " + std::to_string(i) + " is not finite");
  }
  require(!tr.delevitation_time_s || std::isfinite(*tr.delevitation_time_s), "trace.delevitation_time_s",
          "must be finite");
}

// Region D: contact as the simulator found it, else the first sample at or beyond the clearance.
std::optional<double> delevitation_time(const RegionTrace& tr, const RegionDetectionOptions& o, Index first) {
  if (tr.delevitation_time_s) return tr.delevitation_time_s;
  for (Index i = first; i < tr.radial_m.size(); ++i)
    if (tr.radial_m[i] >= o.clearance_m) return tr.time_s[i];
  return std::nullopt;
}

// The instantaneous frequency in force at time t (the sample at or before it).
double frequency_at(const RegionTrace& tr, double t) {
  const auto it = std::upper_bound(tr.time_s.begin(), tr.time_s.end(), t);
  const Index i = it == tr.time_s.begin() ? 0 : Index(it - tr.time_s.begin()) - 1;
  return tr.frequency_hz[i];
}

double median(std::vector<double> v) {
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// A falling crossing of the median between samples i−1 and i (step 3), at its linearly interpolated instant.
struct Crossing {
  double t;
  Index after;  ///< first sample at or after the crossing
};

std::vector<Crossing> falling_crossings(const RegionTrace& tr, double m, Index first, Index end) {
  std::vector<Crossing> c;
  for (Index i = first + 1; i < end; ++i) {
    const double y0 = tr.y_m[i - 1] - m, y1 = tr.y_m[i] - m;
    if (y0 > 0 && y1 <= 0) c.push_back({tr.time_s[i - 1] + y0 / (y0 - y1) * (tr.time_s[i] - tr.time_s[i - 1]), i});
  }
  return c;
}

// Step 5: the mean of y over [a, b], the trapezoidal rule on the samples with the two partial intervals
// at the ends interpolated linearly (the falling crossings sit at the response's inflection, where linear
// interpolation is accurate), so that a full period of a sine averages to its bias to well below ζ.
double period_mean(const RegionTrace& tr, const Crossing& a, const Crossing& b, double m) {
  double integral = 0.0;
  double t_prev = a.t, y_prev = m;  // y equals the median at a crossing
  for (Index i = a.after; i < b.after; ++i) {
    integral += 0.5 * (y_prev + tr.y_m[i]) * (tr.time_s[i] - t_prev);
    t_prev = tr.time_s[i];
    y_prev = tr.y_m[i];
  }
  integral += 0.5 * (y_prev + m) * (b.t - t_prev);
  return integral / (b.t - a.t);
}

// Step 4: the first period at least `growth` times the one before; its start is the onset of region C.
void find_region_c(const std::vector<Crossing>& c, const RegionDetectionOptions& o, const RegionTrace& tr,
                   RegionOnsets& r) {
  for (Index j = 2; j < c.size(); ++j) {
    const double ratio = (c[j].t - c[j - 1].t) / (c[j - 1].t - c[j - 2].t);
    r.largest_period_ratio = std::max(r.largest_period_ratio, ratio);
    if (ratio >= o.period_growth) {
      r.t_bc_s = c[j - 1].t;
      r.f_bc_hz = frequency_at(tr, c[j - 1].t);
      return;
    }
  }
}

// Step 6: with a_j the mean over period j, the gradient g_j = a_j − a_{j−1} (metres per period) and its
// change h_j = g_j − g_{j−1}; the first period with |h_j| > ζ starts region B.
void find_region_b(const std::vector<Crossing>& c, const RegionDetectionOptions& o, const RegionTrace& tr, double m,
                   RegionOnsets& r) {
  std::vector<double> a;
  for (Index j = 0; j + 1 < c.size(); ++j) {
    a.push_back(period_mean(tr, c[j], c[j + 1], m));
    if (a.size() < 3) continue;
    const Index k = a.size() - 1;
    const double change = std::abs((a[k] - a[k - 1]) - (a[k - 1] - a[k - 2]));
    r.largest_gradient_change_m = std::max(r.largest_gradient_change_m, change);
    if (change > o.zeta_m) {
      r.t_ab_s = c[j].t;
      r.f_ab_hz = frequency_at(tr, c[j].t);
      return;
    }
  }
}

}  // namespace

void validate_detection_options(const RegionDetectionOptions& o) {
  require(std::isfinite(o.zeta_m) && o.zeta_m > 0, "zeta", "must be a finite number > 0");
  require(std::isfinite(o.period_growth) && o.period_growth > 1, "period_growth", "must be a finite number > 1");
  require(std::isfinite(o.clearance_m) && o.clearance_m > 0, "clearance", "must be a finite number > 0");
  require(std::isfinite(o.analysis_start_s), "analysis_start", "must be finite");
}

RegionOnsets detect_regions(const RegionTrace& tr, const RegionDetectionOptions& o) {
  validate(tr);
  validate_detection_options(o);
  const Index first = Index(std::lower_bound(tr.time_s.begin(), tr.time_s.end(), o.analysis_start_s) - tr.time_s.begin());
  RegionOnsets r;
  r.t_d_s = delevitation_time(tr, o, first);
  if (r.t_d_s) r.f_d_hz = frequency_at(tr, *r.t_d_s);
  // The response is analysed up to contact: what follows is the rotor on its retainer, not the bearing.
  const Index end = r.t_d_s ? Index(std::upper_bound(tr.time_s.begin(), tr.time_s.end(), *r.t_d_s) - tr.time_s.begin())
                            : tr.time_s.size();
  r.end_frequency_hz = tr.frequency_hz[end == 0 ? 0 : end - 1];
  if (end < first + 3) return r;  // delevitated before the analysis started: D alone
  r.median_y_m = median(std::vector<double>(tr.y_m.begin() + std::ptrdiff_t(first), tr.y_m.begin() + std::ptrdiff_t(end)));
  const std::vector<Crossing> c = falling_crossings(tr, r.median_y_m, first, end);
  r.periods = c.empty() ? 0 : int(c.size()) - 1;
  find_region_c(c, o, tr, r);
  find_region_b(c, o, tr, r.median_y_m, r);
  return r;
}

}  // namespace ambstudio::fagraph
