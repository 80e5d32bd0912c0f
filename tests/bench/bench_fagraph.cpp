// Frequency-amplitude graph speed (issue 14, "Benchmark"): the 24-amplitude graph of the self-sensing
// bearing (table 2.2) injected at point 2 (controller output, amplitudes in A) on y, sweeps from 5 Hz up to
// 600 Hz and, after the first delevitation, to the lowest delevitation frequency so far (step 7, waves of
// four), on 2 threads. The issue states the grid as 10–200 µm; point 2 takes amperes, so the grid is the
// current a 10–200 µm position error asks of the PID's proportional gain (kp = 20 000 A/m: 0.2–4 A).
// Counters: simulated seconds (all sweeps) and simulated seconds per wall second. Target: < 20 s.
#include <benchmark/benchmark.h>

#include "amb/system_parameters.hpp"
#include "fagraph/frequency_amplitude_graph.hpp"

using namespace ambstudio;

namespace {

void SelfSensingPoint2(benchmark::State& state) {
  const amb::SystemParameters p = amb::load_system("self_sensing");
  fagraph::GraphOptions o;
  for (int k = 0; k < 24; ++k) o.amplitudes.push_back(p.kp * (10e-6 + (200e-6 - 10e-6) * k / 23));
  o.point = amb::InjectionPoint::ControllerOutput;
  o.sweep.f_max_hz = 600;
  jobs::ThreadPool pool(2);
  fagraph::FrequencyAmplitudeGraph g;
  for (auto _ : state) g = fagraph::compute_graph(p, o, pool);
  state.counters["simulated_s"] = g.simulated_s;
  state.counters["simulated_per_wall_s"] = g.simulated_s / g.wall_s;
}
BENCHMARK(SelfSensingPoint2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
