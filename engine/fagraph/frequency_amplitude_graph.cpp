#include "fagraph/frequency_amplitude_graph.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::fagraph {
namespace {

std::vector<double> sorted_amplitudes(const std::vector<double>& grid) {
  require(!grid.empty(), "amplitudes", "must list at least one amplitude");
  for (std::size_t i = 0; i < grid.size(); ++i)
    require(std::isfinite(grid[i]) && grid[i] > 0, "amplitudes[" + std::to_string(i) + "]",
            "must be a finite number > 0 (got " + format_number(grid[i]) + ")");
  std::vector<double> a = grid;
  std::sort(a.begin(), a.end());
  require(std::adjacent_find(a.begin(), a.end()) == a.end(), "amplitudes", "must be distinct");
  return a;
}

void validate(const GraphOptions& o) {
  require(o.wave_size >= 1, "wave_size", "must be at least 1");
  require(std::isfinite(o.record_rate_hz) && o.record_rate_hz > 0, "record_rate", "must be a finite number > 0");
  require(std::isfinite(o.consistency_tolerance_hz), "consistency_tolerance", "must be finite");
  validate_detection_options(o.detection);
}

// The simulator's options for one sweep: x and y recorded, stop at contact (region D ends the analysis).
amb::SimulationOptions sweep_options(const GraphOptions& g, const signals::Excitation& e,
                                     const std::optional<amb::DcmCalibration>& dcm) {
  amb::SimulationOptions o;
  o.duration = double(e.values.rows()) / e.sample_rate_hz;
  o.output_rate_hz = g.record_rate_hz;
  o.signals = {"x", "y"};
  o.point = g.point;
  o.axis = g.axis;
  o.injection = g.axis == amb::InjectionAxis::XY ? Eigen::MatrixXd(e.values.replicate(1, 2)) : e.values;
  o.injection_rate_hz = e.sample_rate_hz;
  o.on_contact = amb::ContactBehaviour::Stop;
  o.seed = g.seed;
  o.cancel = g.cancel;
  o.dcm = dcm;
  return o;
}

RegionTrace trace_of(const io::TimeSeries& record, const SweepSchedule& schedule, const amb::SimulationSummary& s) {
  RegionTrace tr;
  const Eigen::VectorXd x = record.signal("x"), y = record.signal("y");
  for (Eigen::Index i = 0; i < record.samples(); ++i) {
    const double t = record.start_time + double(i) / record.sample_rate_hz;
    tr.time_s.push_back(t);
    tr.y_m.push_back(y(i));
    tr.radial_m.push_back(std::hypot(x(i), y(i)));
    tr.frequency_hz.push_back(schedule.frequency_at(t));
  }
  if (!s.levitated) tr.delevitation_time_s = s.delevitation_time;
  return tr;
}

io::TimeSeries trace_record(const RegionTrace& tr, const io::TimeSeries& record) {
  io::TimeSeries out = io::layout_of({"x", "y", "radial", "f"}, {"m", "m", "m", "Hz"}, record.sample_rate_hz);
  out.start_time = record.start_time;
  out.values.resize(record.samples(), 4);
  out.values.col(0) = record.signal("x");
  out.values.col(1) = record.signal("y");
  for (Eigen::Index i = 0; i < record.samples(); ++i) {
    out.values(i, 2) = tr.radial_m[std::size_t(i)];
    out.values(i, 3) = tr.frequency_hz[std::size_t(i)];
  }
  return out;
}

GraphRow run_row(const amb::SystemParameters& system, const GraphOptions& g, const SweepSchedule& schedule,
                 double amplitude, const std::optional<amb::DcmCalibration>& dcm) {
  const signals::Excitation e = schedule.excitation(amplitude);
  amb::TimeSeriesSink sink;
  const amb::SimulationSummary s = amb::simulate(system, sweep_options(g, e, dcm), sink);
  const RegionTrace tr = trace_of(sink.record(), schedule, s);
  GraphRow row;
  row.amplitude = amplitude;
  row.onsets = detect_regions(tr, g.detection);
  row.f_ab_hz = row.onsets.f_ab_hz;
  row.f_bc_hz = row.onsets.f_bc_hz;
  row.f_d_hz = row.onsets.f_d_hz;
  row.sweep_f_max_hz = schedule.step_frequencies_hz().back();
  row.max_radial_m = s.max_radial_m;
  row.simulated_s = s.simulated_time;
  if (g.keep_traces) row.trace = trace_record(tr, sink.record());
  return row;
}

// Step 7 across waves: the lowest delevitation frequency so far bounds every later sweep.
double reduced_f_max(const std::vector<GraphRow>& done, double f_max) {
  for (const GraphRow& r : done)
    if (r.f_d_hz) f_max = std::min(f_max, *r.f_d_hz);
  return f_max;
}

}  // namespace

std::vector<BoundaryRow> boundary_rows(const std::vector<GraphRow>& rows) {
  std::vector<BoundaryRow> b;
  for (const GraphRow& r : rows) b.push_back({r.amplitude, r.f_ab_hz, r.f_bc_hz, r.f_d_hz, r.onsets.end_frequency_hz});
  return b;
}

FrequencyAmplitudeGraph compute_graph(const amb::SystemParameters& system, const GraphOptions& options,
                                      jobs::ThreadPool& pool) {
  const auto started = std::chrono::steady_clock::now();
  const std::vector<double> amplitudes = sorted_amplitudes(options.amplitudes);
  validate(options);
  const SweepSchedule full(options.sweep);
  GraphOptions g = options;
  g.detection.clearance_m = system.retainer_clearance;
  g.detection.analysis_start_s = full.analysis_start_s();
  // One DCM calibration for every sweep (the simulator would calibrate per run otherwise).
  const std::optional<amb::DcmCalibration> dcm =
      system.dcm_self_sensing ? std::optional(amb::calibrate_dcm(system)) : std::nullopt;
  FrequencyAmplitudeGraph graph;
  graph.system = system.name;
  std::mutex report;
  std::size_t finished = 0;
  for (std::size_t first = 0; first < amplitudes.size(); first += std::size_t(g.wave_size)) {
    const std::size_t count = std::min(std::size_t(g.wave_size), amplitudes.size() - first);
    const SweepSchedule schedule = full.truncated(reduced_f_max(graph.rows, full.options().f_max_hz));
    jobs::BatchOptions batch;
    batch.cancel = g.cancel;
    batch.label = "frequency-amplitude graph";
    std::vector<GraphRow> wave = pool.map(
        count,
        [&](std::size_t i) {
          GraphRow row = run_row(system, g, schedule, amplitudes[first + i], dcm);
          const std::lock_guard lock(report);
          ++finished;
          if (g.on_row) g.on_row(first + i, row);
          if (g.progress) g.progress(double(finished) / double(amplitudes.size()), "frequency-amplitude graph");
          return row;
        },
        batch);
    for (GraphRow& r : wave) graph.rows.push_back(std::move(r));
  }
  ConsistencyOptions c;
  c.tolerance_hz = g.consistency_tolerance_hz < 0 ? g.sweep.step_hz : g.consistency_tolerance_hz;
  graph.consistency = check_consistency(boundary_rows(graph.rows), c);
  for (const GraphRow& r : graph.rows) graph.simulated_s += r.simulated_s;
  g.progress = nullptr;
  g.on_row = nullptr;
  g.amplitudes = amplitudes;
  graph.options = g;
  graph.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return graph;
}

}  // namespace ambstudio::fagraph
