// Both weight fitters of engine/uncertainty on a 1,000-point ETFE: the bundled synthetic one
// (resources/examples/additive_weight_etfe.csv, figure-4.6-like, complex noise of relative size 0.4).
#include <benchmark/benchmark.h>

#include "uncertainty/lowest_order_weight_fit.hpp"
#include "uncertainty/thesis_weight_fit.hpp"

using namespace ambstudio::uncertainty;

namespace {

const MagnitudeData& etfe() {
  static const MagnitudeData data = read_magnitude_data(AMBSTUDIO_SOURCE_DIR "/resources/examples/additive_weight_etfe.csv");
  return data;
}

void BM_ThesisWeightFit(benchmark::State& state) {
  ThesisWeightFitOptions options;
  options.accelerate = state.range(0) != 0;
  for (auto _ : state) {
    const WeightFit fit = fit_weight_thesis(etfe(), options);
    state.counters["order_den"] = fit.order_den;
    state.counters["proposals"] = fit.iterations;
  }
}
BENCHMARK(BM_ThesisWeightFit)->Arg(1)->Arg(0)->ArgName("footnote16")->Unit(benchmark::kMillisecond);

void BM_LowestOrderWeightFit(benchmark::State& state) {
  LowestOrderWeightFitOptions options;
  options.tol_db = static_cast<double>(state.range(0));
  for (auto _ : state) {
    const WeightFit fit = fit_weight_lowest_order(etfe(), options);
    state.counters["order_den"] = fit.order_den;
    state.counters["over_db"] = fit.deviation.max_over_db;
  }
}
BENCHMARK(BM_LowestOrderWeightFit)->Arg(3)->Arg(1)->ArgName("tol_db")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
