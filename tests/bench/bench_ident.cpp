// Identification speed (issue 16): N4SID on 100,000 samples of 4 inputs and 2 outputs at order 9, then PEM
// refinement (prediction focus) from it. The data come from a seeded random stable 9-state system with
// white inputs and white output noise. Run: ./build/release/tests/bench/bench_ident
#include <benchmark/benchmark.h>

#include <random>

#include "ident/pem.hpp"
#include "ident/subspace.hpp"
#include "lti/simulate.hpp"

using namespace ambstudio;

namespace {

struct Data {
  Eigen::MatrixXd u, y;
};

const Data& data() {
  static const Data d = [] {
    std::mt19937_64 rng(16);
    std::normal_distribution<double> g;
    const auto gauss = [&](Eigen::Index r, Eigen::Index c) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return g(rng); })); };
    Eigen::MatrixXd A = gauss(9, 9);
    A *= 0.95 / Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().cwiseAbs().maxCoeff();
    const lti::StateSpace sys(A, gauss(9, 4), gauss(2, 9), Eigen::MatrixXd::Zero(2, 4), 1.0);
    Data out{gauss(100000, 4), {}};
    out.y = lti::lsim(sys, out.u).y + 0.1 * gauss(100000, 2);
    return out;
  }();
  return d;
}

ident::SubspaceOptions order9() {
  ident::SubspaceOptions o;
  o.order = 9;
  return o;
}

void N4sid100kSamples4x2Order9(benchmark::State& state) {
  const Data& d = data();
  for (auto _ : state) benchmark::DoNotOptimize(ident::subspace_identify(d.u, d.y, 1.0, order9()));
}
BENCHMARK(N4sid100kSamples4x2Order9)->Unit(benchmark::kMillisecond);

void PemAfterN4sid100kSamples4x2Order9(benchmark::State& state) {
  const Data& d = data();
  const ident::SubspaceResult start = ident::subspace_identify(d.u, d.y, 1.0, order9());
  for (auto _ : state) {
    const ident::PemResult r = ident::pem_refine(start.model, d.u, d.y, false);
    state.counters["evaluations"] = r.evaluations;
    state.counters["loss_before"] = r.loss_before;
    state.counters["loss_after"] = r.loss_after;
  }
}
BENCHMARK(PemAfterN4sid100kSamples4x2Order9)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
