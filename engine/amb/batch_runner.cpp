#include "amb/batch_runner.hpp"

namespace ambstudio::amb {
namespace {

// Discards rows (summary-only jobs).
class NullSink : public SignalSink {
 public:
  void begin(const std::vector<std::string>&, double) override {}
  void write(const double*) override {}
  void end() override {}
};

}  // namespace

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
          r.summary = simulate(jobs[i].system, o, r.record);
        } else {
          NullSink sink;
          r.summary = simulate(jobs[i].system, o, sink);
        }
        return r;
      },
      options.batch);
}

}  // namespace ambstudio::amb
