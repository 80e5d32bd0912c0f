#pragma once
// The run test for stationarity (reference section 3.1.2, Bendat & Piersol): a record is cut into n
// segments, one moment is computed per segment, and the number of runs above/below the whole-record value
// is compared with the exact run distribution. All four moments vote.
#include <Eigen/Dense>
#include <array>

#include "stats/moments.hpp"

namespace ambstudio::stats {

/// P(R = r) for the number of runs R in a random arrangement of n1 symbols of one kind and n2 of the other
/// (Wald–Wolfowitz, exact): P(2k) = 2 C(n1−1, k−1) C(n2−1, k−1)/C(n, n1),
/// P(2k+1) = [C(n1−1, k−1) C(n2−1, k) + C(n1−1, k) C(n2−1, k−1)]/C(n, n1).
double run_probability(int runs, int n1, int n2);
/// P(R ≤ r).
double run_cdf(int runs, int n1, int n2);

/// Two-sided acceptance interval at significance α: [lower, upper] with lower the largest count such that
/// P(R < lower) ≤ α/2 and upper the smallest such that P(R > upper) ≤ α/2. For n1 = n2 = 30, α = 0.05 this
/// is [24, 38]; Bendat & Piersol's table (quoted by the reference as 22 and 39) lists r_{n;1−α/2} = 22 and
/// r_{n;α/2} = 39 with the convention "accept if 22 < r ≤ 39", i.e. [23, 39] — a slightly wider interval
/// whose tails are below α/2 but not the tightest that is.
struct RunInterval {
  int lower = 0, upper = 0;
  double p_below = 0;  ///< P(R < lower)
  double p_above = 0;  ///< P(R > upper)
};
RunInterval run_acceptance_interval(int n1, int n2, double significance = 0.05);

/// Runs of `values` above/below `reference` (values equal to it are dropped, as usual for the test).
struct RunCount {
  int runs = 0, above = 0, below = 0;
};
RunCount count_runs(const Eigen::VectorXd& values, double reference);

struct RunTestOptions {
  int segments = 60;         ///< n, even (reference: 60 segments; ≥ ~1000 samples per segment)
  double significance = 0.05;
  MomentKind kind = MomentKind::Classical;
};

struct RunTestResult {
  int order = 0;          ///< moment tested (1 … 4)
  RunCount count;
  RunInterval interval;
  bool stationary = true; ///< runs within the interval
};

/// The run test for one moment order.
RunTestResult run_test(const Eigen::VectorXd& x, int order, const RunTestOptions& options = {});

enum class StationarityVerdict { Stationary, NonStationary, Tie };

struct StationarityResult {
  std::array<RunTestResult, 4> tests;
  int votes_stationary = 0;
  /// Majority of the four moments. A 2–2 tie is not an acceptance of stationarity: footnote 10 reads it as a
  /// sample too short for the test (a random walk typically fails mean and variance and passes the others).
  StationarityVerdict verdict = StationarityVerdict::Tie;
};

/// All four moments and the majority vote.
StationarityResult stationarity_test(const Eigen::VectorXd& x, const RunTestOptions& options = {});

}  // namespace ambstudio::stats
