#include "stats/run_test.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace ambstudio::stats {
namespace {

double log_choose(int n, int k) {
  if (k < 0 || k > n) return -INFINITY;
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
}

}  // namespace

double run_probability(int r, int n1, int n2) {
  require(n1 >= 1 && n2 >= 1, "run_probability", "need at least one value on each side");
  if (r < 2 || r > n1 + n2) return 0.0;
  const double total = log_choose(n1 + n2, n1);
  const int k = r / 2;
  if (r % 2 == 0) return 2.0 * std::exp(log_choose(n1 - 1, k - 1) + log_choose(n2 - 1, k - 1) - total);
  return std::exp(log_choose(n1 - 1, k - 1) + log_choose(n2 - 1, k) - total) +
         std::exp(log_choose(n1 - 1, k) + log_choose(n2 - 1, k - 1) - total);
}

double run_cdf(int r, int n1, int n2) {
  double p = 0.0;
  for (int i = 2; i <= r; ++i) p += run_probability(i, n1, n2);
  return std::min(1.0, p);
}

RunInterval run_acceptance_interval(int n1, int n2, double alpha) {
  require(alpha > 0 && alpha < 1, "run_acceptance_interval", "significance must lie in (0, 1)");
  const int n = n1 + n2;
  RunInterval iv;
  iv.lower = 2;
  while (iv.lower < n && run_cdf(iv.lower, n1, n2) <= alpha / 2) ++iv.lower;  // P(R < lower+1) ≤ α/2
  iv.p_below = run_cdf(iv.lower - 1, n1, n2);
  iv.upper = n;
  while (iv.upper > 2 && 1.0 - run_cdf(iv.upper - 1, n1, n2) <= alpha / 2) --iv.upper;  // P(R > upper−1) ≤ α/2
  iv.p_above = 1.0 - run_cdf(iv.upper, n1, n2);
  return iv;
}

RunCount count_runs(const Eigen::VectorXd& v, double reference) {
  RunCount c;
  int last = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const int side = v(i) > reference ? 1 : v(i) < reference ? -1 : 0;
    if (side == 0) continue;
    (side > 0 ? c.above : c.below)++;
    if (side != last) ++c.runs;
    last = side;
  }
  return c;
}

RunTestResult run_test(const Eigen::VectorXd& x, int order, const RunTestOptions& o) {
  require(o.segments >= 4 && o.segments % 2 == 0, "run test", "the number of segments must be an even integer >= 4");
  const Eigen::Index len = x.size() / o.segments;
  require(len >= 8, "run test", "record too short: " + std::to_string(x.size()) + " samples for " +
                                    std::to_string(o.segments) + " segments (need >= 8 per segment)");
  Eigen::VectorXd values(o.segments);
  for (int s = 0; s < o.segments; ++s) values(s) = moment(x.segment(s * len, len), order, o.kind);
  RunTestResult r;
  r.order = order;
  r.count = count_runs(values, moment(x.head(len * o.segments), order, o.kind));
  if (r.count.above == 0 || r.count.below == 0) {
    r.stationary = false;  // every segment on one side: the moment drifted away from its global value
    return r;
  }
  r.interval = run_acceptance_interval(r.count.above, r.count.below, o.significance);
  r.stationary = r.count.runs >= r.interval.lower && r.count.runs <= r.interval.upper;
  return r;
}

StationarityResult stationarity_test(const Eigen::VectorXd& x, const RunTestOptions& o) {
  StationarityResult s;
  for (int k = 1; k <= 4; ++k) {
    s.tests[k - 1] = run_test(x, k, o);
    s.votes_stationary += s.tests[k - 1].stationary;
  }
  s.verdict = s.votes_stationary > 2   ? StationarityVerdict::Stationary
              : s.votes_stationary < 2 ? StationarityVerdict::NonStationary
                                       : StationarityVerdict::Tie;
  return s;
}

}  // namespace ambstudio::stats
