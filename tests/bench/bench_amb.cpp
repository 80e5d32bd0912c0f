// Simulator speed (issue: nonlinear AMB simulator). Figures:
// - SelfSensingOneSecond: one simulated second of the self-sensing AMB (table 2.2) at full PWM resolution,
//   eddy currents, full reluctance network with iron, DCM self-sensing, recorded at 1 MHz and decimated
//   to 10 kHz, single core; counter realtime_factor = simulated seconds per wall second of the run (the
//   benchmark's time adds the DCM calibration). Target ≥ 10.
//   Arg 0: 0 = every signal recorded, 1 = the y loop's identification signals (reference, controller
//   output, position, DCM estimate; no plant outputs at 1 MHz). Arg 1: 1 = all nonlinear effects on
//   (saturating iron and hysteresis as well); 2 = also every effect the parameter sets do not declare, at
//   moderate values: sensor delay 2 µs, noise 0.1 µm rms, gain error 1 %, offset 1 µm, a 2 N imbalance at
//   100 Hz, 0.2 µs dead time, 5 µm misalignment in x and y, 4.5 A overcurrent comparators.
// - Batch/threads: eight 50 ms runs of the sensed AMB on 1 and 2 threads (scaling).
#include <benchmark/benchmark.h>

#include <map>

#include "amb/batch_runner.hpp"

using namespace ambstudio;
using namespace ambstudio::amb;

namespace {

void SelfSensingOneSecond(benchmark::State& state) {
  std::map<std::string, std::string> effects = {{"eddy_currents", "true"}};
  if (state.range(1) >= 1) effects.insert({{"saturation", "true"}, {"hysteresis", "true"}});
  if (state.range(1) == 2)
    effects.insert({{"sensor_delay", "2e-6"}, {"sensor_noise", "1e-7"}, {"sensor_gain_error", "0.01"},
                    {"sensor_offset", "1e-6"}, {"imbalance_force", "2"}, {"rotation_speed", "100"},
                    {"amplifier_dead_time", "2e-7"}, {"misalignment_x", "5e-6"}, {"misalignment_y", "5e-6"},
                    {"amplifier_current_limit", "4.5"}});
  const SystemParameters p = load_system("self_sensing", effects);
  SimulationOptions o;
  o.duration = 1.0;
  o.output_rate_hz = 10000;
  if (state.range(0) == 1) o.signals = {"ref_y", "u_y", "y", "y_dcm"};
  SimulationSummary summary;
  for (auto _ : state) {
    NullSink sink;
    summary = simulate(p, o, sink);
  }
  state.counters["realtime_factor"] = summary.realtime_factor;
  state.counters["steps"] = double(summary.steps);
  state.counters["rhs"] = double(summary.rhs_evaluations);
  state.counters["expansions"] = double(summary.network.expansions);
}
BENCHMARK(SelfSensingOneSecond)
    ->ArgsProduct({{0, 1}, {0, 1, 2}})
    ->ArgNames({"signals", "all_effects"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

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
