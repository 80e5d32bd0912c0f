// The AMB subsystem chain (engine/pipeline, issue 16's identify-amb) with its defaults: the experiments on the
// simulator, the candidate fits (N4SID then PEM) and the closed-loop selection, on one core. Counters: the
// closed-loop R² of check (a), so that a speed-up that loses accuracy shows. And the dynamic-uncertainty study
// on the identified loop (issue 13, sections 4.4.2, 5.3): two simulator runs and their LTI twins, the ETFEs,
// a weight per channel and the weighted loop's μ sweep of 1,000 points; counters μ peak and scale factor.
#include <benchmark/benchmark.h>

#include "amb/system_parameters.hpp"
#include "pipeline/dynamic_uncertainty.hpp"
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

void run_dynamic(benchmark::State& state, const char* system, pipeline::UncertainSubsystem subsystem) {
  const amb::SystemParameters p = amb::load_system(system);
  pipeline::AmbIdentificationOptions chain;
  chain.experiment.dcm = p.dcm_self_sensing ? std::optional(amb::calibrate_dcm(p)) : std::nullopt;
  const pipeline::AmbLoopModels models = pipeline::loop_models(pipeline::identify_amb(p, chain), p);  // not timed
  pipeline::DynamicUncertaintyOptions o;
  o.subsystem = subsystem;
  o.experiment.dcm = chain.experiment.dcm;
  pipeline::DynamicUncertaintyStudy s;
  for (auto _ : state) s = pipeline::dynamic_uncertainty_study(p, models, o);
  state.counters["channels"] = static_cast<double>(s.channels.size());
  state.counters["mu_peak"] = s.mu.value("mu_upper_peak", -1.0);
  state.counters["scale_factor"] = s.scale_factor;
}

void BM_SelfSensingChain(benchmark::State& state) { run_chain(state, "self_sensing"); }
void BM_DynamicUncertaintySelfSensingPlant(benchmark::State& state) {
  run_dynamic(state, "self_sensing", pipeline::UncertainSubsystem::Plant);
}
void BM_DynamicUncertaintySensedPlant(benchmark::State& state) { run_dynamic(state, "sensed", pipeline::UncertainSubsystem::Plant); }
void BM_SensedChain(benchmark::State& state) { run_chain(state, "sensed"); }

}  // namespace

BENCHMARK(BM_SelfSensingChain)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_SensedChain)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_DynamicUncertaintySelfSensingPlant)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_DynamicUncertaintySensedPlant)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_MAIN();
