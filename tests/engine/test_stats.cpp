// Statistics: exact run distribution (vs. brute-force enumeration and the reference's n = 60 case),
// the run test on white and red noise, robust moments against known normal-distribution values, (3.1)–(3.9).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "stats/binomial_interval.hpp"
#include "stats/fit_measures.hpp"
#include "stats/moments.hpp"
#include "stats/run_test.hpp"

using namespace ambstudio;
using namespace ambstudio::stats;

TEST(RunDistribution, MatchesBruteForceEnumeration) {
  // All C(10, 4) = 210 arrangements of 4 "above" and 6 "below".
  std::vector<int> v = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1};
  std::vector<int> counts(11, 0);
  int total = 0;
  do {
    int runs = 1;
    for (size_t i = 1; i < v.size(); ++i) runs += v[i] != v[i - 1];
    counts[runs]++, total++;
  } while (std::next_permutation(v.begin(), v.end()));
  for (int r = 0; r <= 10; ++r) EXPECT_NEAR(run_probability(r, 4, 6), double(counts[r]) / total, 1e-14) << r;
}

TEST(RunDistribution, SixtySegmentsTailsAndAcceptanceInterval) {
  // Reference section 3.1.2: n = 60 (30 above, 30 below), 95 %.
  EXPECT_NEAR(run_cdf(23, 30, 30), 0.0248, 5e-5);
  EXPECT_NEAR(1.0 - run_cdf(38, 30, 30), 0.0248, 5e-5);  // P(R ≥ 39)
  double sum = 0;
  for (int r = 0; r <= 60; ++r) sum += run_probability(r, 30, 30);
  EXPECT_NEAR(sum, 1.0, 1e-12);
  const RunInterval iv = run_acceptance_interval(30, 30, 0.05);
  EXPECT_EQ(iv.lower, 24);
  EXPECT_EQ(iv.upper, 38);
  EXPECT_LE(iv.p_below, 0.025);
  EXPECT_LE(iv.p_above, 0.025);
  // The table's interval 22 < r ≤ 39 is wider: its tails are smaller than α/2 (conservative).
  EXPECT_LT(run_cdf(22, 30, 30), iv.p_below);
  EXPECT_LT(1.0 - run_cdf(39, 30, 30), iv.p_above);
}

TEST(RunTest, AcceptsWhiteNoiseAndRejectsRedNoise) {
  const int trials = 100;
  int white_ok = 0, red_rejected = 0;
  for (int s = 0; s < trials; ++s) {
    std::mt19937_64 rng(1000 + s);
    std::normal_distribution<double> g;
    Eigen::VectorXd w(60000), red(60000);
    double acc = 0;
    for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = g(rng), red(i) = (acc += g(rng));
    white_ok += stationarity_test(w).verdict == StationarityVerdict::Stationary;
    // Red noise fails the mean and variance tests every time; skewness and kurtosis of a random walk's
    // segments do pass, so the vote is a 2–2 tie, which section 3.1.2 (footnote 10) does not accept.
    const StationarityResult r = stationarity_test(red);
    red_rejected += r.verdict != StationarityVerdict::Stationary && !r.tests[0].stationary && !r.tests[1].stationary;
  }
  EXPECT_GE(white_ok, 95);
  EXPECT_GE(red_rejected, 95);
  RunTestOptions robust{.kind = MomentKind::Robust};
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  Eigen::VectorXd w = Eigen::VectorXd::NullaryExpr(60000, [&] { return g(rng); });
  EXPECT_NE(stationarity_test(w, robust).verdict, StationarityVerdict::NonStationary);
}

TEST(RunTest, BadInputs) {
  EXPECT_THROW(run_test(Eigen::VectorXd::Zero(100), 1, {.segments = 61}), InvalidInput);
  EXPECT_THROW(run_test(Eigen::VectorXd::Zero(100), 1), InvalidInput);  // 60 segments of 1 sample
  EXPECT_THROW(moment(Eigen::VectorXd::Zero(100), 5, MomentKind::Classical), InvalidInput);
}

TEST(Moments, KnownValues) {
  Eigen::VectorXd x(5);
  x << 4, 1, 3, 2, 5;
  EXPECT_DOUBLE_EQ(median(x), 3.0);
  EXPECT_DOUBLE_EQ(quantile(x, 0.25), 2.0);  // type 7: position 1 of 0…4
  EXPECT_DOUBLE_EQ(interquartile_range(x), 2.0);
  EXPECT_DOUBLE_EQ(variance(x), 2.5);
  EXPECT_NEAR(skewness(x), 0.0, 1e-15);
  EXPECT_NEAR(kurtosis(x), 1.7, 1e-12);  // m4/m2² = 6.8/4
  // Large normal sample: kurtosis 3, Moors 1.2331 (Moors 1988), Bowley 0, IQR 1.349 σ.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  Eigen::VectorXd n = Eigen::VectorXd::NullaryExpr(400000, [&] { return g(rng); });
  EXPECT_NEAR(kurtosis(n), 3.0, 0.03);
  EXPECT_NEAR(moors_kurtosis(n), 1.2331, 0.01);
  EXPECT_NEAR(bowley_skewness(n), 0.0, 0.01);
  EXPECT_NEAR(interquartile_range(n), 1.34898, 0.01);
  EXPECT_THROW(skewness(Eigen::VectorXd::Ones(10)), NumericalFailure);
  Eigen::VectorXd bad = x;
  bad(2) = std::nan("");
  EXPECT_THROW(median(bad), InvalidInput);
}

TEST(FitMeasures, RSquaredGainAndHyperplane) {
  Eigen::MatrixXd y(4, 2), yh(4, 2);
  y << 1, 2, 2, 4, 3, 6, 4, 8;
  yh = y;
  EXPECT_DOUBLE_EQ(r_squared(y, yh), 1.0);
  yh.col(0).setConstant(2.5), yh.col(1).setConstant(5.0);  // the means: R² = 0
  EXPECT_NEAR(r_squared(y, yh), 0.0, 1e-15);
  // (3.7) by hand: Σ(y−ȳ)² = 5 + 20 = 25; errors 0.5 on every sample of output 1 → Σe² = 1.
  yh = y;
  yh.col(0).array() += 0.5;
  EXPECT_NEAR(r_squared(y, yh), 1.0 - 1.0 / 25.0, 1e-15);
  EXPECT_NEAR(gain_measure(2.0 * y.col(1), y.col(1)), 2.0, 1e-15);  // (3.8)
  // (3.1)–(3.3): recover a known C from exact data.
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g;
  Eigen::MatrixXd U = Eigen::MatrixXd::NullaryExpr(200, 3, [&] { return g(rng); });
  Eigen::MatrixXd C(2, 3);
  C << 1, -2, 0.5, 3, 0, -1;
  const Hyperplane h = fit_hyperplane(U, U * C.transpose(), false);
  EXPECT_LT((h.C - C).norm(), 1e-12);
  EXPECT_NEAR(h.r_squared, 1.0, 1e-12);
  // Windowed gain (3.9) of y = 3u is 3 everywhere.
  const Eigen::VectorXd gw = windowed_gain(U.col(0), 3.0 * U.col(0), 20);
  EXPECT_NEAR((gw.array() - 3.0).abs().maxCoeff(), 0.0, 1e-12);
  EXPECT_THROW(fit_hyperplane(U.topRows(3), U.topRows(3)), InvalidInput);
  EXPECT_THROW(r_squared(y, yh.topRows(2)), InvalidInput);
}

// The binomial tail P(X ≥ k) or P(X ≤ k) for X ~ Binomial(n, p), summed term by term in logarithms: the
// definition the Clopper–Pearson bounds solve, independent of the beta quantiles that compute them.
namespace {
double binomial_tail(long long k, long long n, double p, bool upper_tail) {
  double sum = 0;
  for (long long j = upper_tail ? k : 0; j <= (upper_tail ? n : k); ++j)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) + j * std::log(p) +
                    (n - j) * std::log1p(-p));
  return sum;
}
}  // namespace

TEST(ClopperPearson, ClosedFormsAtTheEdges) {
  // Beta(1, n) and Beta(n, 1) have closed-form quantiles: for k = 0, 1, n − 1, n the bounds are roots.
  for (long long n : {1, 2, 10, 100, 1000}) {
    EXPECT_DOUBLE_EQ(clopper_pearson(0, n).lower, 0.0);
    EXPECT_NEAR(clopper_pearson(0, n).upper, 1 - std::pow(0.025, 1.0 / n), 1e-13) << n;
    EXPECT_NEAR(clopper_pearson(n, n).lower, std::pow(0.025, 1.0 / n), 1e-13) << n;
    EXPECT_DOUBLE_EQ(clopper_pearson(n, n).upper, 1.0);
    if (n < 2) continue;
    EXPECT_NEAR(clopper_pearson(1, n).lower, 1 - std::pow(0.975, 1.0 / n), 1e-13) << n;
    EXPECT_NEAR(clopper_pearson(n - 1, n).upper, std::pow(0.975, 1.0 / n), 1e-13) << n;
  }
  // 90 %: α/2 = 0.05.
  EXPECT_NEAR(clopper_pearson(0, 20, 0.9).upper, 1 - std::pow(0.05, 1.0 / 20), 1e-13);
}

TEST(ClopperPearson, PublishedValues) {
  // R 4.x, binom.test(5, 10)$conf.int: 0.1870860 0.8129140 (symmetric, as k = n/2 must give).
  const BinomialInterval half = clopper_pearson(5, 10);
  EXPECT_NEAR(half.lower, 0.1870860, 5e-8);
  EXPECT_NEAR(half.upper, 0.8129140, 5e-8);
  EXPECT_NEAR(half.lower + half.upper, 1.0, 1e-14);
  // The rule of three: for k = 0 of large n the 95 % upper bound (one-sided α = 0.025 here) → −ln(0.025)/n.
  EXPECT_NEAR(clopper_pearson(0, 100000).upper * 100000, -std::log(0.025), 1e-3);
}

TEST(ClopperPearson, BoundsSolveTheBinomialTails) {
  for (const auto& [k, n] : {std::pair<long long, long long>{1, 7}, {3, 10}, {17, 50}, {51, 100}, {85, 100},
                            {12, 100}, {333, 1000}, {999, 1000}}) {
    const BinomialInterval b = clopper_pearson(k, n);
    EXPECT_LT(b.lower, double(k) / n);
    EXPECT_GT(b.upper, double(k) / n);
    EXPECT_NEAR(binomial_tail(k, n, b.lower, true), 0.025, 1e-10) << k << "/" << n;
    EXPECT_NEAR(binomial_tail(k, n, b.upper, false), 0.025, 1e-10) << k << "/" << n;
  }
}

TEST(ClopperPearson, CoversEveryProportionWithAtLeastTheConfidence) {
  // Exact coverage for n = 30: Σ_k P(X = k | p) over the k whose interval holds p, on a grid of p. The
  // interval is conservative: never below 95 %.
  const long long n = 30;
  std::vector<BinomialInterval> intervals;
  for (long long k = 0; k <= n; ++k) intervals.push_back(clopper_pearson(k, n));
  double lowest = 1;
  for (int i = 1; i < 1000; ++i) {
    const double p = i / 1000.0;
    double coverage = 0;
    for (long long k = 0; k <= n; ++k)
      if (intervals[k].lower <= p && p <= intervals[k].upper)
        coverage += binomial_tail(k, n, p, true) - (k < n ? binomial_tail(k + 1, n, p, true) : 0.0);
    lowest = std::min(lowest, coverage);
  }
  EXPECT_GE(lowest, 0.95);
  EXPECT_LT(lowest, 0.96);  // and not absurdly wide: the minimum comes close to the nominal level
}

TEST(ClopperPearson, RefusesImpossibleCounts) {
  EXPECT_THROW(clopper_pearson(0, 0), InvalidInput);
  EXPECT_THROW(clopper_pearson(-1, 10), InvalidInput);
  EXPECT_THROW(clopper_pearson(11, 10), InvalidInput);
  EXPECT_THROW(clopper_pearson(1, 10, 1.0), InvalidInput);
  EXPECT_THROW(clopper_pearson(1, 10, std::nan("")), InvalidInput);
}
