// Simulator speed (issue: nonlinear AMB simulator). Figures:
// - SelfSensingOneSecond: one simulated second of the self-sensing AMB (table 2.2) at full PWM resolution,
//   eddy currents, full reluctance network with iron, recorded at 1 MHz and decimated to 10 kHz,
//   single core; counter realtime_factor = simulated seconds per wall second (target ≥ 10).
// - Batch/threads: eight 50 ms runs of the sensed AMB on 1 and 2 threads (scaling).
#include <benchmark/benchmark.h>

#include "amb/batch_runner.hpp"

using namespace ambstudio;
using namespace ambstudio::amb;

namespace {

// Arg 0: every signal recorded; arg 1: the y loop's identification signals (reference, controller output,
// position, DCM estimate), which need no plant outputs at 1 MHz.
void SelfSensingOneSecond(benchmark::State& state) {
  const SystemParameters p = load_system("self_sensing", {{"eddy_currents", "true"}});
  SimulationOptions o;
  o.duration = 1.0;
  o.output_rate_hz = 10000;
  if (state.range(0) == 1) o.signals = {"ref_y", "u_y", "y", "y_dcm"};
  double factor = 0;
  for (auto _ : state) {
    NullSink sink;
    factor = simulate(p, o, sink).realtime_factor;
  }
  state.counters["realtime_factor"] = factor;
}
BENCHMARK(SelfSensingOneSecond)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

void Batch(benchmark::State& state) {
  jobs::ThreadPool pool(static_cast<int>(state.range(0)));
  std::vector<SimulationJob> jobs;
  for (int k = 0; k < 8; ++k) {
    SimulationJob j{load_system("sensed", {{"mass", std::to_string(2.5 + 0.1 * k)}}), {}};
    j.options.duration = 0.05;
    j.options.output_rate_hz = 10000;
    jobs.push_back(j);
  }
  for (auto _ : state) benchmark::DoNotOptimize(run_simulations(jobs, pool));
  state.counters["simulations"] = benchmark::Counter(8 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(Batch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
