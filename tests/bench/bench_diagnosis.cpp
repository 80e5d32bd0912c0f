// "Is this data LTI?" (section 3.1) on 100,000 samples of 2 inputs and 2 outputs: the run test of the four
// signals, the four windowed gains, and R²/γ of a given model (its simulation with x0 estimated) or of an
// N4SID model fitted to the first half. The data come from a seeded stable 4-state system with white inputs
// and white output noise. Run: ./build/release/tests/bench/bench_diagnosis
#include <benchmark/benchmark.h>

#include <random>

#include "ident/data_diagnosis.hpp"
#include "lti/simulate.hpp"

using namespace ambstudio;

namespace {

struct Bench {
  ident::IdentificationData data;
  lti::StateSpace model = lti::StateSpace::gain(Eigen::MatrixXd::Zero(1, 1), 1e-4);
};

const Bench& bench() {
  static const Bench b = [] {
    std::mt19937_64 rng(14);
    std::normal_distribution<double> g;
    const auto gauss = [&](Eigen::Index r, Eigen::Index c) {
      return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return g(rng); }));
    };
    Eigen::MatrixXd A = gauss(4, 4);
    A *= 0.95 / Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().cwiseAbs().maxCoeff();
    Bench out;
    out.model = lti::StateSpace(A, gauss(4, 2), gauss(2, 4), Eigen::MatrixXd::Zero(2, 2), 1e-4);
    out.data.u = gauss(100000, 2);
    out.data.y = lti::lsim(out.model, out.data.u).y + 0.05 * gauss(100000, 2);
    out.data.Ts = 1e-4;
    out.data.input_names = {"u1", "u2"};
    out.data.output_names = {"y1", "y2"};
    return out;
  }();
  return b;
}

void BM_DiagnoseGivenModel(benchmark::State& state) {
  const Bench& b = bench();
  for (auto _ : state) benchmark::DoNotOptimize(ident::diagnose(b.data, b.model));
  state.SetItemsProcessed(state.iterations() * b.data.samples());
}
BENCHMARK(BM_DiagnoseGivenModel)->Unit(benchmark::kMillisecond);

void BM_DiagnoseFittedModel(benchmark::State& state) {
  const Bench& b = bench();
  for (auto _ : state) benchmark::DoNotOptimize(ident::diagnose(b.data, std::nullopt));
  state.SetItemsProcessed(state.iterations() * b.data.samples());
}
BENCHMARK(BM_DiagnoseFittedModel)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
