#pragma once
// The nonlinear 2-DOF AMB simulation (reference chapter 2): digital position controllers, four two-state
// switching amplifiers with PI current loops in differential driving mode, and the magnetic plant
// (reluctance network, coils, point mass). Continuous states are integrated with SUNDIALS ARKODE
// (explicit Runge–Kutta) between the switching and sampling instants, which are known in advance and end
// integration intervals exactly; the retainer-bearing contact and the overcurrent comparators are found
// by root finding.
#include <cstdint>
#include <functional>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "amb/magnetic_plant.hpp"
#include "io/time_series.hpp"
#include "jobs/cancellation.hpp"
#include "lti/state_space.hpp"

namespace ambstudio::amb {

/// Where an excitation enters the loop (figure 3.12): 1 position reference, 2 controller output (current
/// command before differential driving), 3 plant output (added to the measured position).
enum class InjectionPoint { Reference = 1, ControllerOutput = 2, Output = 3 };
enum class InjectionAxis { X, Y, XY };
enum class ContactBehaviour {
  Stop,   ///< end the run at delevitation
  Clamp,  ///< keep the rotor on the retainer circle (radial velocity removed) and go on
};

/// DCM conversion (2.7): ŷ = (i_max − (k2 B̂² + k1 B̂ + k0)) / k_dcm, with i_max the peak ripple (2.8) of
/// coil 1 (top) over a fixed-50 %-duty switching period and B̂ = μ0 N ī / (2 g0) the pole flux density
/// estimated from the period's mean current.
struct DcmCalibration {
  double k_dcm = 0;  ///< A/m: ripple per metre of position
  double k0 = 0;     ///< A
  double k1 = 0;     ///< A/T
  double k2 = 0;     ///< A/T²
  double r_squared = 0;  ///< of the calibration fit
  int points = 0;        ///< static operating points used
  std::string method;
};

struct SimulationOptions {
  double duration = 0.1;              ///< simulated seconds
  double output_rate_hz = 1e6;        ///< recorded rate; below 1 MHz the record is decimated (anti-aliased)
  /// Signals to record, in this order (names of recorded_signals()); empty = all. Fewer signals cost
  /// less: each recorded signal is filtered at 1 MHz, and the plant's outputs (currents, forces, flux
  /// densities) are evaluated at 1 MHz only if one of them is recorded.
  std::vector<std::string> signals;
  InjectionPoint point = InjectionPoint::Reference;
  InjectionAxis axis = InjectionAxis::Y;
  Eigen::MatrixXd injection;          ///< samples × (1 or 2 channels), SI units of the point (m or A); empty = none
  double injection_rate_hz = 0;       ///< rate of `injection` (held between its samples)
  ContactBehaviour on_contact = ContactBehaviour::Stop;
  /// Steps between switching edges: > 0 = fixed steps, an interval between edges taking the fewest equal
  /// steps no longer than this (one step each at the bundled 20–30 kHz PWM; tests check it against the
  /// adaptive run); 0 = adaptive steps with error control at relative_tolerance.
  double fixed_step = 25e-6;          ///< s
  double relative_tolerance = 1e-7;   ///< ARKODE tolerance (adaptive steps); absolute tolerances scale with each state
  PlantOptions plant;                 ///< how the plant evaluates its network (expansion, saturation tolerance)
  /// The position controller: a discrete state-space model (see position_controller.hpp); null = the
  /// system's own (SystemParameters::controller).
  std::shared_ptr<const lti::StateSpace> controller;
  std::uint64_t seed = 1;             ///< random effects (sensor noise): same seed, same bits
  jobs::ProgressCallback progress;
  jobs::CancellationToken cancel;
  /// DCM self-sensing conversion; if absent and the system uses DCM, calibrate_dcm() runs first.
  std::optional<DcmCalibration> dcm;
  /// Static runs (calibration): the rotor is held at rotor_position and does not move.
  bool hold_rotor = false;
  Eigen::Vector2d rotor_position = Eigen::Vector2d::Zero();  ///< m
};

/// Receives the recorded signals row by row, so that long runs need not be held in memory.
class SignalSink {
 public:
  virtual ~SignalSink() = default;
  /// The record's columns (names, units) and rate, before the first row.
  virtual void begin(const io::TimeSeries& layout) = 0;
  virtual void write(const double* row) = 0;
  virtual void end() = 0;
};

struct SimulationSummary {
  bool levitated = true;
  double delevitation_time = -1;  ///< s, −1 if the rotor stayed within the retainer clearance
  double max_radial_m = 0;        ///< largest |(x, y)| seen at the recorded samples
  double simulated_time = 0;      ///< s
  double wall_time = 0;           ///< s, wall-clock time of the run (without a DCM calibration before it)
  double realtime_factor = 0;     ///< simulated / wall-clock seconds
  long samples = 0;               ///< rows written to the sink
  long segments = 0;              ///< integration intervals (between switching edges and sampling instants)
  long restarts = 0;              ///< integrator restarts: the start, events, root functions switched, an edge on a period start
  long steps = 0;                 ///< integrator steps taken
  long rhs_evaluations = 0;
  long comparator_events = 0;     ///< +V pulses ended by the overcurrent comparators (amplifier_current_limit)
  std::string method;             ///< integrator and table used
  std::string controller;         ///< the position controller used (PositionController::description)
  NetworkStatistics network;      ///< the plant's network evaluations (expansion points, saturation error)
  std::optional<DcmCalibration> dcm;  ///< the DCM conversion used (self-sensing systems)
};

/// Where a recorded signal is read from.
enum class SignalSource {
  RotorState,        ///< position x, y and velocity of the rotor
  Reference,         ///< position references (injection point 1)
  CurrentCommand,    ///< position controllers' outputs (with injection point 2)
  CurrentReference,  ///< amplifiers' current references i0 ± u
  CoilVoltage,       ///< the amplifiers' output voltages
  Duty,              ///< the amplifiers' duty cycles
  DcmEstimate,       ///< DCM self-sensing: ripple, flux density estimate, position estimate (section 2.1.4)
  PlantOutput,       ///< coil currents, forces and pole flux densities (evaluated at 1 MHz only if recorded)
};

/// One recorded column: its name, SI unit (ASCII) and source; `index` is its element within the source.
struct RecordedSignal {
  std::string name;
  std::string unit;
  SignalSource source;
  int index;
};

/// The recorded signals of a system, in column order (DCM systems add dcm_i_max, dcm_b_hat, y_dcm): the one
/// table the record's names and units come from.
const std::vector<RecordedSignal>& recorded_signals(const SystemParameters& system);
/// Their names, in column order.
std::vector<std::string> recorded_signal_names(const SystemParameters& system);

/// Calibrates DCM self-sensing automatically from static runs of the simulator: the rotor is held at
/// y ∈ {−150, −100, …, 150} µm (x = 0) with the position controllers off and the y current command offset
/// by i ∈ {−0.6, −0.3, 0, 0.3, 0.6} A; over the settled measurement periods i_max and B̂ are averaged, and
/// (2.7) is fitted by least squares: i_max = k_dcm·y + k2 B̂² + k1 B̂ + k0.
DcmCalibration calibrate_dcm(const SystemParameters& system);

/// Runs one simulation of `system`. Throws InvalidInput for inconsistent options (e.g. a switching
/// frequency that is not an integer multiple of the control frequency) and NumericalFailure if the
/// integrator fails.
SimulationSummary simulate(const SystemParameters& system, const SimulationOptions& options, SignalSink& sink);

/// A sink that discards the rows (runs that need only the summary).
class NullSink : public SignalSink {
 public:
  void begin(const io::TimeSeries&) override {}
  void write(const double*) override {}
  void end() override {}
};

/// A sink that keeps the whole record as an io::TimeSeries (tests, the GUI, batch runs).
class TimeSeriesSink : public SignalSink {
 public:
  void begin(const io::TimeSeries& layout) override;
  void write(const double* row) override;
  void end() override;  ///< moves the rows into record()
  /// The record (complete after end()).
  const io::TimeSeries& record() const { return record_; }
  io::TimeSeries take_record() { return std::move(record_); }

 private:
  io::TimeSeries record_;
  std::vector<double> rows_;  ///< row-major, until end()
};

}  // namespace ambstudio::amb
