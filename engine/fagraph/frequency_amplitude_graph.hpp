#pragma once
// FrequencyAmplitudeGraph (reference section 3.2.3, figures 3.9–3.11, 5.2): for each amplitude of a grid,
// one sweep of the nonlinear simulator and the region boundaries detected in its y response. Sweeps run in
// parallel in waves (see GraphOptions::wave_size); results do not depend on the thread count.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "amb/simulator.hpp"
#include "amb/system_parameters.hpp"
#include "fagraph/consistency.hpp"
#include "fagraph/region_detection.hpp"
#include "fagraph/sweep_schedule.hpp"
#include "io/time_series.hpp"
#include "jobs/cancellation.hpp"
#include "jobs/thread_pool.hpp"

namespace ambstudio::fagraph {

/// One amplitude's sweep and what was detected in it.
struct GraphRow {
  double amplitude = 0;               ///< peak, SI units of the injection point (m at point 1, A at point 2)
  std::optional<double> f_ab_hz, f_bc_hz, f_d_hz;
  double sweep_f_max_hz = 0;          ///< the last step of this row's sweep (after step 7's reduction)
  RegionOnsets onsets;                ///< onset times, the median and how close the thresholds came
  double max_radial_m = 0;            ///< from the simulator
  double simulated_s = 0;
  /// t, x, y, radial and f (the instantaneous frequency) at the recorded rate, with keep_traces only.
  io::TimeSeries trace;
};

/// Called once per finished row (serialized, possibly on a worker thread): a GUI fills its graph as
/// sweeps finish. `index` is the row's place in the ascending amplitude grid.
using RowCallback = std::function<void(std::size_t index, const GraphRow& row)>;

struct GraphOptions {
  std::vector<double> amplitudes;     ///< the grid, any order, distinct, each finite and > 0; rows come ascending
  amb::InjectionPoint point = amb::InjectionPoint::Reference;
  amb::InjectionAxis axis = amb::InjectionAxis::Y;  ///< XY: the same sweep on both axes
  SweepOptions sweep;                 ///< f_max_hz is the first wave's maximum frequency
  RegionDetectionOptions detection;   ///< clearance_m is taken from the system (retainer_clearance)
  /// Step 7 in parallel: amplitudes run in waves of this many, and each wave's sweeps end at the lowest
  /// f_d of all earlier waves. 1 = the reference's sequential algorithm; ≥ the grid's size = no reduction.
  /// Fixed by the user, not by the thread count, so that results are the same on any machine.
  int wave_size = 4;
  double record_rate_hz = 10000;      ///< rate the y response is recorded and analysed at (1 MHz / integer)
  /// Rises of a boundary with amplitude up to this are within the schedule's resolution; < 0 = one step.
  double consistency_tolerance_hz = -1;
  bool keep_traces = false;
  std::uint64_t seed = 1;             ///< of the simulator's random effects (sensor noise), the same for every row
  jobs::ProgressCallback progress;    ///< fraction of rows done
  jobs::CancellationToken cancel;
  RowCallback on_row;
};

struct FrequencyAmplitudeGraph {
  std::string system;                 ///< the system's name
  GraphOptions options;               ///< as run (callbacks cleared), with the detection's clearance
  std::vector<GraphRow> rows;         ///< ascending amplitude
  Consistency consistency;
  double wall_s = 0;
  double simulated_s = 0;             ///< all sweeps together
};

/// Throws InvalidInput naming the field (amplitudes, fmax, fmin, step, rate, zeta, wave_size, …) before
/// anything runs, Cancelled if cancelled, NumericalFailure if a simulation fails.
FrequencyAmplitudeGraph compute_graph(const amb::SystemParameters& system, const GraphOptions& options,
                                      jobs::ThreadPool& pool);

/// The rows as consistency checking sees them.
std::vector<BoundaryRow> boundary_rows(const std::vector<GraphRow>& rows);

}  // namespace ambstudio::fagraph
