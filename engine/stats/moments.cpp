#include "stats/moments.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/errors.hpp"

namespace ambstudio::stats {
namespace {

void check(const Eigen::VectorXd& x, Eigen::Index min_size, const char* what) {
  require(x.size() >= min_size, what, "needs at least " + std::to_string(min_size) + " values");
  require(x.allFinite(), what, "values contain NaN or Inf");
}

double central_moment(const Eigen::VectorXd& x, int k) {
  const double m = x.mean();
  return (x.array() - m).pow(k).mean();
}

std::vector<double> sorted(const Eigen::VectorXd& x) {
  std::vector<double> v(x.data(), x.data() + x.size());
  std::sort(v.begin(), v.end());
  return v;
}

double quantile_sorted(const std::vector<double>& v, double p) {
  const double h = (v.size() - 1) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - lo) * (v[hi] - v[lo]);
}

double ratio(double num, double den, const char* what) {
  if (den == 0.0) throw NumericalFailure(std::string(what) + ": undefined for a sample with zero spread");
  return num / den;
}

}  // namespace

double mean(const Eigen::VectorXd& x) {
  check(x, 1, "mean");
  return x.mean();
}

double variance(const Eigen::VectorXd& x) {
  check(x, 2, "variance");
  return (x.array() - x.mean()).square().sum() / double(x.size() - 1);
}

double skewness(const Eigen::VectorXd& x) {
  check(x, 2, "skewness");
  return ratio(central_moment(x, 3), std::pow(central_moment(x, 2), 1.5), "skewness");
}

double kurtosis(const Eigen::VectorXd& x) {
  check(x, 2, "kurtosis");
  const double m2 = central_moment(x, 2);
  return ratio(central_moment(x, 4), m2 * m2, "kurtosis");
}

double quantile(const Eigen::VectorXd& x, double p) {
  check(x, 1, "quantile");
  require(p >= 0 && p <= 1, "quantile", "probability must lie in [0, 1]");
  return quantile_sorted(sorted(x), p);
}

double median(const Eigen::VectorXd& x) { return quantile(x, 0.5); }

double interquartile_range(const Eigen::VectorXd& x) {
  check(x, 1, "interquartile_range");
  const auto v = sorted(x);
  return quantile_sorted(v, 0.75) - quantile_sorted(v, 0.25);
}

double bowley_skewness(const Eigen::VectorXd& x) {
  check(x, 3, "bowley_skewness");
  const auto v = sorted(x);
  const double q1 = quantile_sorted(v, 0.25), q2 = quantile_sorted(v, 0.5), q3 = quantile_sorted(v, 0.75);
  return ratio(q3 + q1 - 2 * q2, q3 - q1, "Bowley skewness");
}

double moors_kurtosis(const Eigen::VectorXd& x) {
  check(x, 8, "moors_kurtosis");
  const auto v = sorted(x);
  auto e = [&](int i) { return quantile_sorted(v, i / 8.0); };
  return ratio((e(7) - e(5)) + (e(3) - e(1)), e(6) - e(2), "Moors kurtosis");
}

double moment(const Eigen::VectorXd& x, int order, MomentKind kind) {
  const bool robust = kind == MomentKind::Robust;
  switch (order) {
    case 1: return robust ? median(x) : mean(x);
    case 2: return robust ? interquartile_range(x) : variance(x);
    case 3: return robust ? bowley_skewness(x) : skewness(x);
    case 4: return robust ? moors_kurtosis(x) : kurtosis(x);
  }
  throw InvalidInput("moment: order must be 1, 2, 3 or 4, got " + std::to_string(order));
}

}  // namespace ambstudio::stats
