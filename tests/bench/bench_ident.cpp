// Identification speed (issue 16): N4SID on 100,000 samples of 4 inputs and 2 outputs at order 9, then PEM
// refinement (prediction focus) from it. The data come from a seeded random stable 9-state system with
// white inputs and white output noise. Run: ./build/release/tests/bench/bench_ident
//   --write-data=FILE.csv   writes those data (columns u1 … u4, y1, y2, rate 1 Hz) and exits;
//   --data=FILE.csv         identifies from such a file instead (the same file Octave's n4sid is timed on,
//                           scripts/oracles/ident_bench_vs_octave.sh).
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <random>
#include <string>

#include "ident/pem.hpp"
#include "ident/subspace.hpp"
#include "io/time_series.hpp"
#include "lti/simulate.hpp"

using namespace ambstudio;

namespace {

struct Data {
  Eigen::MatrixXd u, y;
};

Data generated() {
  std::mt19937_64 rng(16);
  std::normal_distribution<double> g;
  const auto gauss = [&](Eigen::Index r, Eigen::Index c) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return g(rng); })); };
  Eigen::MatrixXd A = gauss(9, 9);
  A *= 0.95 / Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().cwiseAbs().maxCoeff();
  const lti::StateSpace sys(A, gauss(9, 4), gauss(2, 9), Eigen::MatrixXd::Zero(2, 4), 1.0);
  Data out{gauss(100000, 4), {}};
  out.y = lti::lsim(sys, out.u).y + 0.1 * gauss(100000, 2);
  return out;
}

const std::vector<std::string> kNames = {"u1", "u2", "u3", "u4", "y1", "y2"};

std::string data_file;  // --data=FILE; empty: generated

const Data& data() {
  static const Data d = [] {
    if (data_file.empty()) return generated();
    const io::TimeSeries ts = io::read_time_series(data_file, {1.0, "t"});
    return Data{ts.columns({kNames.begin(), kNames.begin() + 4}), ts.columns({kNames.begin() + 4, kNames.end()})};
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

// The same with the Hankel factor by QR (the route for ill-conditioned data; SubspaceOptions).
void N4sidQr100kSamples4x2Order9(benchmark::State& state) {
  const Data& d = data();
  ident::SubspaceOptions o = order9();
  o.cholesky_max_condition = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ident::subspace_identify(d.u, d.y, 1.0, o));
}
BENCHMARK(N4sidQr100kSamples4x2Order9)->Unit(benchmark::kMillisecond);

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

int main(int argc, char** argv) {
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg.rfind("--write-data=", 0) == 0) {
      const Data d = generated();
      io::TimeSeries ts;
      ts.names = kNames;
      ts.values.resize(d.u.rows(), 6);
      ts.values << d.u, d.y;
      ts.sample_rate_hz = 1.0;
      io::write_time_series(arg.substr(std::strlen("--write-data=")), ts);
      return 0;
    }
    if (arg.rfind("--data=", 0) == 0) {
      data_file = arg.substr(std::strlen("--data="));
      for (int j = k; j + 1 < argc; ++j) argv[j] = argv[j + 1];  // not an option of Google Benchmark
      --argc, --k;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
