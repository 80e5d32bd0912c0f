// The residual-to-effect workflow (issue 12) on 100,000 samples of one input and one output with the whole
// effect library: a linear model fitted (PEM, simulation focus, order from the singular values) on the first
// half, the residual's signature on the second, every plausible effect fitted and scored, greedily. The data:
// a mass–spring–damper (5 Hz, ζ = 0.1) with a cubic hardening spring, driven by low-pass noise at 100 Hz
// (explicit Euler at 10 sub-steps; the data's realism is not what is timed), 1 % white output noise.
// Run: ./build/release/tests/bench/bench_discrepancy
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "discrepancy/discrepancy_analysis.hpp"

using namespace ambstudio;

namespace {

ident::IdentificationData record(Eigen::Index N) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> g;
  const double Ts = 0.01, w = 2 * M_PI * 5, h = Ts / 10;
  Eigen::VectorXd u(N), y(N);
  double lp = 0, p = 0, v = 0;
  for (Eigen::Index k = 0; k < N; ++k) {
    lp = 0.7 * lp + 0.3 * g(rng);  // low-pass noise
    u[k] = 3 * lp;
    y[k] = p;
    for (int s = 0; s < 10; ++s) {
      const double a = w * w * (u[k] - p - 0.1 * p * p * p) - 2 * 0.1 * w * v;
      p += h * v, v += h * a;
    }
  }
  const double sd = std::sqrt((y.array() - y.mean()).square().mean());
  for (Eigen::Index k = 0; k < N; ++k) y[k] += 0.01 * sd * g(rng);
  return ident::IdentificationData{u, y, Ts, {"u"}, {"y"}};
}

void BM_DiscrepancyWholeLibrary(benchmark::State& state) {
  const ident::IdentificationData d = record(100000);
  const ident::DataSplit split{{0, 50000}, {50000, 100000}};
  discrepancy::DiscrepancyResult r;
  for (auto _ : state) {
    r = discrepancy::analyse_discrepancy(d, split, std::nullopt);
    benchmark::DoNotOptimize(r.final.nrmse.data());
  }
  std::printf("final NRMSE %.4g %% after %zu effect(s)%s%s\n", 100 * r.final.combined, r.effects.size(), r.effects.empty() ? "" : ", first ", r.effects.empty() ? "" : r.effects[0].name.c_str());
  state.counters["effects"] = static_cast<double>(r.effects.size());
  state.counters["nrmse_before_pct"] = 100 * r.baseline.combined;
  state.counters["nrmse_after_pct"] = 100 * r.final.combined;
}
BENCHMARK(BM_DiscrepancyWholeLibrary)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
