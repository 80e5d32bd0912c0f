// Monte Carlo speed (issue 13, "Benchmark"): the nonlinear Monte Carlo of 100 one-second trials of the
// self-sensing bearing (table 2.2), K_D drawn in 38 A s/m · (1 ± 50 %), no excitation (the rotor starts centred
// and gravity pulls it), on 2 threads; the DCM calibration once. Every trial levitates, so each runs its whole
// second: the slowest case. Counters: trials, simulated seconds per wall second, p_unstable. Target: < 10 s.
#include <benchmark/benchmark.h>

#include "validate/monte_carlo.hpp"

using namespace ambstudio;

namespace {

void SelfSensingKd50(benchmark::State& state) {
  validate::NonlinearStudy study;
  study.trial.system = "self_sensing";
  study.trial.duration_s = 1;
  study.vary = validate::parse_variations("K_D=±50%");
  validate::MonteCarloOptions options;
  options.trials = 100;
  jobs::ThreadPool pool(2);
  validate::MonteCarloResult r;
  for (auto _ : state) r = validate::run_nonlinear_monte_carlo(study, options, pool);
  double simulated = 0;
  for (const validate::Trial& t : r.trials) simulated += t.delevitation_time_s.value_or(study.trial.duration_s);
  state.counters["trials"] = double(r.trials.size());
  state.counters["simulated_per_wall_s"] = simulated / r.wall_s;
  state.counters["p_unstable"] = r.estimate.p;
}
BENCHMARK(SelfSensingKd50)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
