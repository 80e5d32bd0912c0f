#pragma once
// Many independent simulations (sweeps, Monte Carlo) on all cores through the engine's thread pool.
// Each job is a complete simulation with its own parameters and options, so results do not depend on the
// number of threads or on the order in which jobs run.
#include <vector>

#include "amb/simulator.hpp"
#include "jobs/thread_pool.hpp"

namespace ambstudio::amb {

struct SimulationJob {
  SystemParameters system;
  SimulationOptions options;  ///< its progress callback is ignored; the batch reports per finished job
};

struct SimulationJobResult {
  SimulationSummary summary;
  io::TimeSeries record;  ///< empty unless keep_records
};

struct BatchRunOptions {
  bool keep_records = false;
  jobs::BatchOptions batch;  ///< cancellation and progress (fraction of jobs done)
};

std::vector<SimulationJobResult> run_simulations(const std::vector<SimulationJob>& jobs, jobs::ThreadPool& pool,
                                                 const BatchRunOptions& options = {});

}  // namespace ambstudio::amb
