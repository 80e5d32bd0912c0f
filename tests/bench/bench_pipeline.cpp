// The AMB subsystem chain (engine/pipeline, issue 16's identify-amb) with its defaults: the experiments on the
// simulator, the candidate fits (N4SID then PEM) and the closed-loop selection, on one core. Counters: the
// closed-loop R² of check (a), so that a speed-up that loses accuracy shows.
#include <benchmark/benchmark.h>

#include "amb/system_parameters.hpp"
#include "pipeline/subsystem_identification.hpp"

using namespace ambstudio;

namespace {

void run_chain(benchmark::State& state, const char* system) {
  const amb::SystemParameters p = amb::load_system(system);
  pipeline::AmbIdentificationOptions o;
  o.experiment.dcm = p.dcm_self_sensing ? std::optional(amb::calibrate_dcm(p)) : std::nullopt;  // not timed
  pipeline::AmbIdentificationResult r;
  for (auto _ : state) r = pipeline::identify_amb(p, o);
  state.counters["r2_a_x_percent"] = r.checks.at(0).r2_x.value_or(-1e9);
  state.counters["r2_a_y_percent"] = r.checks.at(0).r2_y.value_or(-1e9);
  state.counters["candidates"] = static_cast<double>(r.candidates.size());
}

void BM_SelfSensingChain(benchmark::State& state) { run_chain(state, "self_sensing"); }
void BM_SensedChain(benchmark::State& state) { run_chain(state, "sensed"); }

}  // namespace

BENCHMARK(BM_SelfSensingChain)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_SensedChain)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_MAIN();
