// LTI core speed figures (issue: foundation): frequency response of a 50-state 4×4 system on 1,000
// frequencies; lsim of a 9-state discrete system over 10⁶ samples; H∞ of a seeded random stable 50-state
// 4×4 system (issue 15: compare with Octave's norm(sys, inf, 1e-10) on the same system, exported and timed
// by scripts/oracles/lti_vs_octave.m). Run: ./build/tests/bench/bench_lti
#include <benchmark/benchmark.h>

#include <random>

#include "lti/conversions.hpp"
#include "lti/frequency_response.hpp"
#include "lti/norms.hpp"
#include "lti/simulate.hpp"

using namespace ambstudio::lti;

namespace {

StateSpace random_system(int n, int m, int p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  A -= (Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff() + 0.5) * Eigen::MatrixXd::Identity(n, n);
  return StateSpace(A, Eigen::MatrixXd::NullaryExpr(n, m, [&] { return g(rng); }),
                    Eigen::MatrixXd::NullaryExpr(p, n, [&] { return g(rng); }), Eigen::MatrixXd::Zero(p, m));
}

void FrequencyResponse50States4x4On1000Frequencies(benchmark::State& state) {
  const StateSpace s = random_system(50, 4, 4, 1);
  const auto f = logspace_hz(0.01, 1000, 1000);
  for (auto _ : state) benchmark::DoNotOptimize(frequency_response(s, f));
  state.SetItemsProcessed(state.iterations() * 1000);  // frequencies per second
}
BENCHMARK(FrequencyResponse50States4x4On1000Frequencies)->Unit(benchmark::kMillisecond);

void Lsim9StateDiscreteMillionSamples(benchmark::State& state) {
  const StateSpace d = c2d(random_system(9, 2, 2, 2), 1.4e-5);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  const Eigen::MatrixXd u = Eigen::MatrixXd::NullaryExpr(1000000, 2, [&] { return g(rng); });
  for (auto _ : state) benchmark::DoNotOptimize(lsim(d, u));
  state.SetItemsProcessed(state.iterations() * 1000000);  // samples per second
}
BENCHMARK(Lsim9StateDiscreteMillionSamples)->Unit(benchmark::kMillisecond);

void HinfNorm50States(benchmark::State& state) {
  const StateSpace s = random_system(50, 4, 4, 4);
  for (auto _ : state) benchmark::DoNotOptimize(hinf_norm(s));
}
BENCHMARK(HinfNorm50States)->Unit(benchmark::kMillisecond);

// The same system at relative accuracy 1e-10 (Octave's norm(sys, inf, 1e-10); its default is 1e-2).
void HinfNorm50States4x4RelTol1e10(benchmark::State& state) {
  const StateSpace s = random_system(50, 4, 4, 4);
  PeakGainOptions o;
  o.relative_tolerance = 1e-10;
  int iterations = 0;
  for (auto _ : state) {
    const PeakGain r = hinf_norm(s, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.value);
  }
  state.counters["hamiltonian_eigenproblems"] = iterations;
}
BENCHMARK(HinfNorm50States4x4RelTol1e10)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
