#include "amb/batch_runner.hpp"

namespace ambstudio::amb {
std::vector<SimulationJobResult> run_simulations(const std::vector<SimulationJob>& jobs, jobs::ThreadPool& pool,
                                                 const BatchRunOptions& options) {
  return pool.map(
      jobs.size(),
      [&](std::size_t i) {
        SimulationOptions o = jobs[i].options;
        o.progress = nullptr;
        o.cancel = options.batch.cancel;
        SimulationJobResult r;
        if (options.keep_records) {
          TimeSeriesSink sink;
          r.summary = simulate(jobs[i].system, o, sink);
          r.record = sink.take_record();
        } else {
          NullSink sink;
          r.summary = simulate(jobs[i].system, o, sink);
        }
        return r;
      },
      options.batch);
}

}  // namespace ambstudio::amb
