// μ sweep of a 30-state closed loop with three real scalar blocks on 1,000 frequencies (issue 13's target:
// under 1 s on one core), and the appendix C sweep. The loop is a seeded random stable system, so the run
// is the same everywhere.
#include <benchmark/benchmark.h>

#include <random>

#include "../engine/slicot_ab13md.hpp"
#include "lti/frequency_response.hpp"
#include "mu/appendix_c.hpp"
#include "mu/mu_sweep.hpp"

namespace {

using namespace ambstudio;

// Stable: A = S − (ρ(S) + 0.1) I for a random S, so every eigenvalue lies left of −0.1.
lti::StateSpace random_loop(int states, int channels, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n;
  auto random = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int k = 0; k < c; ++k) m(i, k) = n(rng);
    return m;
  };
  Eigen::MatrixXd A = random(states, states);
  A -= (A.eigenvalues().cwiseAbs().maxCoeff() + 0.1) * Eigen::MatrixXd::Identity(states, states);
  return lti::StateSpace(A, random(states, channels), random(channels, states), Eigen::MatrixXd::Zero(channels, channels));
}

void BM_MuSweep30States3Real(benchmark::State& state) {
  const lti::StateSpace M = random_loop(30, 3, 2026);
  const auto blocks = mu::BlockStructure::parse("r1,r1,r1");
  mu::MuSweepOptions o;
  o.fmin_hz = 1e-3, o.fmax_hz = 1e2, o.points = 1000;
  double peak = 0;
  for (auto _ : state) {
    const mu::MuSweep s = mu::mu_sweep(M, blocks, o);
    peak = s.peak_upper;
    benchmark::DoNotOptimize(peak);
    state.counters["peak_upper"] = s.peak_upper;
    state.counters["peak_lower"] = s.peak_lower;
    state.counters["refined"] = s.refined_points;
  }
}
BENCHMARK(BM_MuSweep30States3Real)->Unit(benchmark::kMillisecond)->Iterations(3);

// The same 1,000 frequencies through SLICOT's AB13MD (upper bound only, no lower bound or refinement), and
// through our upper bound alone, for a like-for-like comparison.
struct SameGrid {
  lti::StateSpace M = random_loop(30, 3, 2026);
  mu::BlockStructure blocks = mu::BlockStructure::parse("r1,r1,r1");
  lti::TransferMatrixEvaluator tf{M};
  std::vector<double> grid = lti::logspace_hz(1e-3, 1e2, 1000);
};

void BM_Ab13mdSameGrid(benchmark::State& state) {
  const SameGrid g;
  for (auto _ : state) {
    double peak = 0;
    int info = 0;
    for (double f : g.grid) peak = std::max(peak, testing::ab13md_bound(g.tf.at_frequency(f), g.blocks, info));
    state.counters["peak_upper"] = peak;
  }
}
BENCHMARK(BM_Ab13mdSameGrid)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_UpperBoundSameGrid(benchmark::State& state) {
  const SameGrid g;
  for (auto _ : state) {
    double peak = 0;
    std::vector<double> warm;
    for (double f : g.grid) {
      const mu::UpperBound ub = mu::mu_upper_bound(g.tf.at_frequency(f), g.blocks, {}, warm);
      warm = ub.scaling_parameters;
      peak = std::max(peak, ub.value);
    }
    state.counters["peak_upper"] = peak;
  }
}
BENCHMARK(BM_UpperBoundSameGrid)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_MuSweepAppendixC(benchmark::State& state) {
  const mu::ParametricStudy study = mu::appendix_c_study();
  mu::MuSweepOptions o;
  o.fmin_hz = 1e-4, o.fmax_hz = 0.5;
  for (auto _ : state) benchmark::DoNotOptimize(mu::mu_sweep(study.M, study.blocks, o).peak_upper);
}
BENCHMARK(BM_MuSweepAppendixC)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
