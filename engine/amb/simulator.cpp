#include "amb/simulator.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "amb/position_controller.hpp"
#include "amb/power_amplifier.hpp"
#include "core/errors.hpp"
#include "spectral/streaming_decimator.hpp"
#include "stats/fit_measures.hpp"

namespace ambstudio::amb {
namespace {

constexpr double kBaseRate = 1e6;  // internal recording rate, as in the reference (section 3.5)

// SUNDIALS resources, freed in reverse order.
struct Integrator {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, abstol = nullptr, sample = nullptr;
  void* mem = nullptr;
  ~Integrator() {
    if (mem) ERKStepFree(&mem);
    if (sample) N_VDestroy(sample);
    if (abstol) N_VDestroy(abstol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void check(int flag, const char* call) {
  if (flag < 0) throw NumericalFailure(std::string("ARKODE ") + call + " failed with flag " + std::to_string(flag));
}

// The hybrid system: continuous plant plus the discrete controller and amplifiers' held outputs.
class Run {
 public:
  Run(const SystemParameters& p, const SimulationOptions& o, SignalSink& sink)
      : p_(p), o_(o), sink_(sink), plant_(p), Tsw_(1.0 / p.switching_frequency),
        ratio_(static_cast<int>(std::lround(p.switching_frequency / p.control_frequency))),
        controller_x_(p.kp, p.ki, p.kd, 1.0 / p.control_frequency),
        controller_y_(p.kp, p.ki, p.kd, 1.0 / p.control_frequency) {
    for (int m = 0; m < kMagnets; ++m) amplifiers_.emplace_back(p.amplifier_kp, p.amplifier_ki, p.duty_min, p.duty_max);
    current_reference_.setConstant(p.bias_current);
    voltage_.setConstant(p.supply_voltage);
    if (o.dcm) dcm_ = *o.dcm;
    delay_samples_ = std::lround(p.sensor_delay * kBaseRate);
  }

  SimulationSummary execute();

  // Rotating imbalance force F (cos 2πft, sin 2πft).
  Eigen::Vector2d imbalance(double t) const {
    if (p_.imbalance_force == 0) return Eigen::Vector2d::Zero();
    const double a = 2 * M_PI * p_.rotation_speed * t;
    return p_.imbalance_force * Eigen::Vector2d(std::cos(a), std::sin(a));
  }

  static int rhs(double t, N_Vector y, N_Vector ydot, void* self) {
    auto* r = static_cast<Run*>(self);
    const Eigen::Map<const PlantState> s(N_VGetArrayPointer(y));
    Eigen::Map<PlantState> d(N_VGetArrayPointer(ydot));
    try {
      d = r->plant_.derivative(s, r->voltage_, r->imbalance(t));
      if (r->o_.hold_rotor) d.tail<4>().setZero();
    } catch (const NumericalFailure&) {
      return 1;  // recoverable: the step is retried smaller (the rotor cannot pass the retainer anyway)
    }
    return 0;
  }
  static int contact(double, N_Vector y, double* g, void* self) {
    const double* s = N_VGetArrayPointer(y);
    g[0] = static_cast<Run*>(self)->p_.retainer_clearance - std::hypot(s[4], s[5]);
    return 0;
  }

 private:
  double injection_at(double t, int channel) const;
  void control_step(double t, const PlantState& s);
  void amplifier_step(const Eigen::Vector4d& coil_currents);
  void record(const PlantState& s);
  void reset(double t, const PlantState& s);
  void advance_to(double stop, long total_samples, long& next_sample, double& t, PlantState& s, bool& stopped);
  void finish_measurement();
  Eigen::Vector2d sensor_reading(const PlantState& s);

  const SystemParameters& p_;
  const SimulationOptions& o_;
  SignalSink& sink_;
  MagneticPlant plant_;
  double Tsw_;
  int ratio_;
  PositionController controller_x_, controller_y_;
  std::vector<PowerAmplifier> amplifiers_;
  Eigen::Vector4d current_reference_, voltage_, duty_ = Eigen::Vector4d::Constant(0.5);
  Eigen::Vector2d reference_ = Eigen::Vector2d::Zero(), command_ = Eigen::Vector2d::Zero();
  // DCM self-sensing (section 2.1.4): odd switching periods are measurement periods for coils 1 and 3.
  bool measuring_ = false;
  double ripple_integral_ = 0, ripple_duration_ = 0, ripple_max_ = -1e300;
  double i_max_ = 0, b_hat_ = 0, y_dcm_ = 0;
  std::optional<DcmCalibration> dcm_;
  // Position sensors: delay line of 1 MHz samples, seeded noise.
  long delay_samples_ = 0;
  std::deque<Eigen::Vector2d> history_;
  std::mt19937_64 rng_{o_.seed};
  std::normal_distribution<double> normal_;
  Integrator in_;
  N_Vector sample_ = nullptr;  ///< scratch for interpolated samples
  std::unique_ptr<spectral::StreamingDecimator> decimator_;
  SimulationSummary summary_;
};

double Run::injection_at(double t, int channel) const {
  if (o_.injection.size() == 0) return 0.0;
  const auto k = static_cast<Eigen::Index>(std::floor(t * o_.injection_rate_hz + 1e-9));
  if (k < 0 || k >= o_.injection.rows()) return 0.0;
  return o_.injection(k, std::min<Eigen::Index>(channel, o_.injection.cols() - 1));
}

// Position controller sample: reference and measurement (with injections), then differential driving
// (figure 2.3): coil 1/3 (top/bottom) get i0 ± i_y, coil 2/4 (right/left) i0 ± i_x.
void Run::control_step(double t, const PlantState& s) {
  Eigen::Vector2d inj(0, 0);
  const bool on_x = o_.axis != InjectionAxis::Y, on_y = o_.axis != InjectionAxis::X;
  if (on_x) inj.x() = injection_at(t, 0);
  if (on_y) inj.y() = injection_at(t, o_.axis == InjectionAxis::XY ? 1 : 0);
  reference_ = o_.point == InjectionPoint::Reference ? inj : Eigen::Vector2d::Zero();
  Eigen::Vector2d measured = sensor_reading(s);
  if (p_.dcm_self_sensing) measured.y() = y_dcm_;  // the y sensor is replaced by the DCM estimate
  if (o_.point == InjectionPoint::Output) measured += inj;
  command_ = {controller_x_.update(reference_.x(), measured.x()), controller_y_.update(reference_.y(), measured.y())};
  if (o_.point == InjectionPoint::ControllerOutput) command_ += inj;
  const double i0 = p_.bias_current;
  current_reference_ = Eigen::Vector4d(i0 + command_.y(), i0 + command_.x(), i0 - command_.y(), i0 - command_.x())
                           .cwiseMax(0.0);  // a coil's current command cannot be negative
}

// Sensors: (1 + gain error)·position(t − delay) + offset + noise.
Eigen::Vector2d Run::sensor_reading(const PlantState& s) {
  // The delay line holds at most delay + 1 samples, so its front is the sample `delay` ago (or the oldest).
  const Eigen::Vector2d pos = delay_samples_ > 0 && !history_.empty() ? history_.front() : Eigen::Vector2d(s(4), s(5));
  Eigen::Vector2d reading = (1 + p_.sensor_gain_error) * pos + Eigen::Vector2d::Constant(p_.sensor_offset);
  if (p_.sensor_noise > 0) reading += p_.sensor_noise * Eigen::Vector2d(normal_(rng_), normal_(rng_));
  return reading;
}

void Run::amplifier_step(const Eigen::Vector4d& i) {
  for (int m = 0; m < kMagnets; ++m) {
    const bool y_coil = m == 0 || m == 2;
    duty_(m) = measuring_ && y_coil ? PowerAmplifier::kMeasurementDuty : amplifiers_[m].duty(current_reference_(m), i(m));
  }
}

// (2.8): i_max = max over the period of (i − mean i) for coil 1, then (2.7). The coil current is sampled at
// the switching instants, where its extremes are (it is piecewise linear between them, with the eddy
// jumps at the instants), so the peak is exact; the mean is the exact trapezoidal mean of the pieces. A
// 1 MHz sample grid would miss the peak by up to 1 µs of slope, ≈ 8 mA ≈ 90 µm of position.
void Run::finish_measurement() {
  if (ripple_duration_ <= 0) return;
  const double mean = ripple_integral_ / ripple_duration_;
  i_max_ = ripple_max_ - mean;
  b_hat_ = kMu0 * p_.turns_per_magnet() * mean / (2 * p_.nominal_air_gap());
  if (dcm_) y_dcm_ = (i_max_ - (dcm_->k2 * b_hat_ * b_hat_ + dcm_->k1 * b_hat_ + dcm_->k0)) / dcm_->k_dcm;
  ripple_integral_ = ripple_duration_ = 0, ripple_max_ = -1e300;
}

void Run::record(const PlantState& s) {
  const PlantOutputs out = plant_.outputs(s, voltage_);
  double row[48];
  int c = 0;
  for (int k = 4; k < 8; ++k) row[c++] = s(k);
  row[c++] = reference_.x(), row[c++] = reference_.y();
  row[c++] = command_.x(), row[c++] = command_.y();
  for (int m = 0; m < kMagnets; ++m) row[c++] = current_reference_(m);
  for (int m = 0; m < kMagnets; ++m) row[c++] = out.current(m);
  for (int m = 0; m < kMagnets; ++m) row[c++] = voltage_(m);
  for (int m = 0; m < kMagnets; ++m) row[c++] = duty_(m);
  row[c++] = out.magnetic.force.x(), row[c++] = out.magnetic.force.y();
  for (int k = 0; k < kPoles; ++k) row[c++] = out.magnetic.flux_density[k];
  if (p_.dcm_self_sensing) row[c++] = i_max_, row[c++] = b_hat_, row[c++] = y_dcm_;
  summary_.max_radial_m = std::max(summary_.max_radial_m, std::hypot(s(4), s(5)));
  if (delay_samples_ > 0) {
    history_.emplace_back(s(4), s(5));
    if (history_.size() > std::size_t(delay_samples_) + 1) history_.pop_front();
  }
  decimator_->push(row);
}

void Run::reset(double t, const PlantState& s) {
  std::copy(s.data(), s.data() + kPlantStates, N_VGetArrayPointer(in_.y));
  check(ERKStepReset(in_.mem, t, in_.y), "ERKStepReset");
}

// Integrates from t to `stop` (no discontinuity in between) one ARKODE step at a time; the 1 MHz samples
// that fall inside each step are interpolated from its dense output (ERKStepGetDky), so sampling costs no
// extra integrator calls. Retainer contact ends the interval early (stop) or is clamped.
void Run::advance_to(double stop, long total_samples, long& next_sample, double& t, PlantState& s, bool& stopped) {
  auto record_until = [&](double t_hi) {
    while (next_sample < total_samples) {
      const double ts = double(next_sample) / kBaseRate;
      if (ts > t_hi + 1e-15) break;
      PlantState sample;
      check(ERKStepGetDky(in_.mem, std::min(ts, t_hi), 0, sample_), "ERKStepGetDky");
      std::copy(N_VGetArrayPointer(sample_), N_VGetArrayPointer(sample_) + kPlantStates, sample.data());
      record(sample);
      ++next_sample;
    }
  };
  // A sample exactly at the interval start (e.g. t = 0) is the current state.
  if (next_sample < total_samples && std::abs(double(next_sample) / kBaseRate - t) <= 1e-15) {
    record(s);
    ++next_sample;
  }
  while (t < stop - 1e-15) {
    double tret = t;
    const int flag = ERKStepEvolve(in_.mem, stop, in_.y, &tret, ARK_ONE_STEP);
    check(flag, "ERKStepEvolve");
    record_until(tret);
    std::copy(N_VGetArrayPointer(in_.y), N_VGetArrayPointer(in_.y) + kPlantStates, s.data());
    t = tret;
    if (flag == ARK_ROOT_RETURN) {
      if (summary_.levitated) summary_.levitated = false, summary_.delevitation_time = t;
      if (o_.on_contact == ContactBehaviour::Stop) {
        stopped = true;
        return;
      }
      // Clamp: back just inside the circle, outward radial velocity removed.
      const double r = std::hypot(s(4), s(5)), nx = s(4) / r, ny = s(5) / r;
      s(4) = nx * p_.retainer_clearance * (1 - 1e-9), s(5) = ny * p_.retainer_clearance * (1 - 1e-9);
      const double vr = s(6) * nx + s(7) * ny;
      if (vr > 0) s(6) -= vr * nx, s(7) -= vr * ny;
      reset(t, s);
      check(ERKStepSetStopTime(in_.mem, stop), "ERKStepSetStopTime");
    }
  }
}

SimulationSummary Run::execute() {
  require(std::abs(ratio_ * p_.control_frequency - p_.switching_frequency) < 1e-6 * p_.switching_frequency,
          "system: control_frequency", "the switching frequency must be an integer multiple of it");
  require(o_.duration > 0 && std::isfinite(o_.duration), "simulation duration", "must be a positive number of seconds");
  require(o_.output_rate_hz > 0 && o_.output_rate_hz <= kBaseRate, "output rate", "must lie in (0, 1 MHz]");
  const double factor_d = kBaseRate / o_.output_rate_hz;
  const int factor = static_cast<int>(std::lround(factor_d));
  require(std::abs(factor - factor_d) < 1e-9 * factor_d, "output rate", "must divide 1 MHz by an integer");
  require(o_.injection.size() == 0 || o_.injection_rate_hz > 0, "injection", "needs its sampling rate");
  require(o_.injection.size() == 0 || o_.axis != InjectionAxis::XY || o_.injection.cols() == 2, "injection",
          "axis xy needs a two-channel excitation");

  const auto wall_start = std::chrono::steady_clock::now();
  const auto names = recorded_signal_names(p_);
  decimator_ = std::make_unique<spectral::StreamingDecimator>(static_cast<int>(names.size()), kBaseRate, factor,
                                                              [this](const double* row) { sink_.write(row); });
  sink_.begin(names, o_.output_rate_hz);

  PlantState s = plant_.state_with_currents(o_.rotor_position.x(), o_.rotor_position.y(),
                                            Eigen::Vector4d::Constant(p_.bias_current));
  check(SUNContext_Create(nullptr, &in_.ctx), "SUNContext_Create");
  in_.y = N_VNew_Serial(kPlantStates, in_.ctx);
  in_.abstol = N_VNew_Serial(kPlantStates, in_.ctx);
  in_.sample = N_VNew_Serial(kPlantStates, in_.ctx);
  sample_ = in_.sample;
  double* tol = N_VGetArrayPointer(in_.abstol);
  const double phi_scale = std::abs(s(0)) > 0 ? std::abs(s(0)) : 1e-4;
  for (int k = 0; k < 4; ++k) tol[k] = o_.relative_tolerance * phi_scale;
  tol[4] = tol[5] = o_.relative_tolerance * p_.retainer_clearance;
  tol[6] = tol[7] = o_.relative_tolerance * p_.retainer_clearance * p_.control_frequency;
  std::copy(s.data(), s.data() + kPlantStates, N_VGetArrayPointer(in_.y));
  in_.mem = ERKStepCreate(&Run::rhs, 0.0, in_.y, in_.ctx);
  if (!in_.mem) throw NumericalFailure("ARKODE ERKStepCreate failed");
  check(ERKStepSetUserData(in_.mem, this), "ERKStepSetUserData");
  check(ERKStepSVtolerances(in_.mem, o_.relative_tolerance, in_.abstol), "ERKStepSVtolerances");
  check(ERKStepSetTableNum(in_.mem, ARKODE_BOGACKI_SHAMPINE_4_2_3), "ERKStepSetTableNum");
  check(ERKStepSetMaxNumSteps(in_.mem, 100000), "ERKStepSetMaxNumSteps");
  check(ERKStepRootInit(in_.mem, 1, &Run::contact), "ERKStepRootInit");
  summary_.method = "ARKODE ERKStep, Bogacki-Shampine 3(2), stop at every switching and sampling instant";

  const long periods = std::lround(std::ceil(o_.duration / Tsw_ - 1e-9));
  const long total_samples = std::lround(o_.duration * kBaseRate);
  long next_sample = 0;  // index of the next 1 MHz sample to record
  double t = 0.0;
  bool stopped = false;
  for (long k = 0; k < periods && !stopped; ++k) {
    const double t0 = k * Tsw_;
    if (measuring_) finish_measurement();
    measuring_ = p_.dcm_self_sensing && k % 2 == 1;
    if (k % ratio_ == 0) control_step(t0, s);
    const Eigen::Vector4d i_start = plant_.outputs(s, voltage_).current;  // sampled by the amplifiers
    amplifier_step(i_start);
    // Centre-aligned PWM: coil m is at −V, switches to +V at t0 + (1 − d)T/2 and back to −V at
    // t0 + (1 + d)T/2, so the current sampled at t0 is the period's average (regular sampling).
    std::array<std::pair<double, int>, 2 * kMagnets> edges;
    for (int m = 0; m < kMagnets; ++m) {
      // Dead time: with positive current the bridge's turn-on edge comes late (the diodes keep −V).
      const double dead = i_start(m) > 0 ? p_.amplifier_dead_time : 0.0;
      edges[2 * m] = {t0 + 0.5 * (1 - duty_(m)) * Tsw_ + dead, m};
      edges[2 * m + 1] = {t0 + 0.5 * (1 + duty_(m)) * Tsw_, m};
      if (edges[2 * m].first > edges[2 * m + 1].first) edges[2 * m].first = edges[2 * m + 1].first;
    }
    std::sort(edges.begin(), edges.end());
    voltage_.setConstant(-p_.supply_voltage);
    reset(t0, s);
    const double t_end = std::min((k + 1) * Tsw_, o_.duration);
    for (int e = 0; e <= 2 * kMagnets && !stopped; ++e) {
      const double stop = e < 2 * kMagnets ? std::min(edges[e].first, t_end) : t_end;
      if (stop > t) {
        check(ERKStepSetStopTime(in_.mem, stop), "ERKStepSetStopTime");
        // The dynamics between edges are smooth and slow compared with a switching period: try the whole
        // interval as the first step (error control still rejects it if too long); this saves ARKODE's
        // initial-step estimation, which costs several right-hand sides after every restart.
        check(ERKStepSetInitStep(in_.mem, stop - t), "ERKStepSetInitStep");
        ++summary_.segments;
        const double t_start = t, ripple_start = measuring_ ? plant_.outputs(s, voltage_).current(0) : 0.0;
        const PlantState s_start = s;
        advance_to(stop, total_samples, next_sample, t, s, stopped);
        plant_.update_hysteresis(s_start, s);
        if (measuring_) {
          const double ripple_end = plant_.outputs(s, voltage_).current(0);
          ripple_integral_ += 0.5 * (ripple_start + ripple_end) * (t - t_start);
          ripple_duration_ += t - t_start;
          ripple_max_ = std::max({ripple_max_, ripple_start, ripple_end});
        }
      }
      if (e < 2 * kMagnets && edges[e].first < t_end && !stopped) {
        voltage_(edges[e].second) = -voltage_(edges[e].second);
        reset(t, s);
      }
    }
    if (o_.progress && k % 2000 == 0) o_.progress(double(k) / periods, "simulating");
    if (k % 256 == 0) o_.cancel.throw_if_cancelled();
  }
  decimator_->finish();
  sink_.end();
  long nfe = 0;
  ERKStepGetNumRhsEvals(in_.mem, &nfe);
  summary_.rhs_evaluations = nfe;
  summary_.samples = decimator_->written();
  summary_.dcm = dcm_;
  summary_.simulated_time = t;
  summary_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  summary_.realtime_factor = summary_.wall_time > 0 ? t / summary_.wall_time : 0;
  return summary_;
}

}  // namespace

std::vector<std::string> recorded_signal_names(const SystemParameters& system) {
  std::vector<std::string> n = {"x", "y", "vx", "vy", "ref_x", "ref_y", "u_x", "u_y"};
  for (const char* base : {"i_ref", "i", "v", "duty"})
    for (int m = 1; m <= kMagnets; ++m) n.push_back(std::string(base) + std::to_string(m));
  n.push_back("force_x");
  n.push_back("force_y");
  for (int k = 1; k <= kPoles; ++k) n.push_back("B" + std::to_string(k));
  if (system.dcm_self_sensing) n.insert(n.end(), {"dcm_i_max", "dcm_b_hat", "y_dcm"});
  return n;
}

DcmCalibration calibrate_dcm(const SystemParameters& system) {
  SystemParameters p = system;
  p.kp = p.ki = p.kd = 0;  // controllers off: the current commands are set directly
  p.gravity = false;
  std::vector<std::array<double, 3>> rows;  // y, B̂, i_max
  for (double y = -150e-6; y <= 150e-6 + 1e-12; y += 50e-6)
    for (double i = -0.6; i <= 0.6 + 1e-12; i += 0.3) {
      SimulationOptions o;
      o.duration = 40.0 / p.switching_frequency;
      o.output_rate_hz = 1e6;
      o.hold_rotor = true;
      o.rotor_position = {0.0, y};
      o.point = InjectionPoint::ControllerOutput;
      o.injection = Eigen::MatrixXd::Constant(1, 1, i);
      o.injection_rate_hz = 1.0 / o.duration;
      o.dcm = DcmCalibration{1.0, 0, 0, 0, 0, 0, "raw ripple"};
      MemorySink sink;
      Run run(p, o, sink);
      run.execute();
      // Settled: the second half of the run.
      const Eigen::Index n = sink.rows();
      rows.push_back({y, sink.column("dcm_b_hat").tail(n / 2).mean(), sink.column("dcm_i_max").tail(n / 2).mean()});
    }
  Eigen::MatrixXd U(rows.size(), 3);  // columns y, B̂², B̂ (intercept added by the fit)
  Eigen::MatrixXd Y(rows.size(), 1);
  for (size_t r = 0; r < rows.size(); ++r) {
    U(r, 0) = rows[r][0], U(r, 1) = rows[r][1] * rows[r][1], U(r, 2) = rows[r][1];
    Y(r, 0) = rows[r][2];
  }
  const stats::Hyperplane h = stats::fit_hyperplane(U, Y, true);
  DcmCalibration c;
  c.k_dcm = h.C(0, 0), c.k2 = h.C(0, 1), c.k1 = h.C(0, 2), c.k0 = h.intercept(0);
  c.r_squared = h.r_squared;
  c.points = static_cast<int>(rows.size());
  c.method = "least squares of (2.7) over static runs: rotor held at 7 y positions x 5 current offsets";
  if (!(std::abs(c.k_dcm) > 0)) throw NumericalFailure("DCM calibration: the ripple does not depend on the position");
  return c;
}

SimulationSummary simulate(const SystemParameters& system, const SimulationOptions& options, SignalSink& sink) {
  validate(system, "system '" + system.name + "'");
  SimulationOptions o = options;
  if (system.dcm_self_sensing && !o.dcm) o.dcm = calibrate_dcm(system);
  Run run(system, o, sink);
  return run.execute();
}

void MemorySink::begin(const std::vector<std::string>& n, double rate) {
  names = n, rate_hz = rate;
  data.clear();
}

void MemorySink::write(const double* row) { data.insert(data.end(), row, row + names.size()); }

Eigen::VectorXd MemorySink::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  require(it != names.end(), "simulation record", "no signal named '" + name + "'");
  const auto c = it - names.begin();
  Eigen::VectorXd v(rows());
  for (Eigen::Index r = 0; r < rows(); ++r) v(r) = data[r * names.size() + c];
  return v;
}

}  // namespace ambstudio::amb
