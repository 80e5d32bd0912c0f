#include "amb/simulator.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "amb/dcm_estimator.hpp"
#include "amb/dense_trajectory.hpp"
#include "amb/fixed_length_vector_ops.hpp"
#include "amb/position_controller.hpp"
#include "amb/position_sensors.hpp"
#include "amb/power_amplifier.hpp"
#include "amb/pwm_period.hpp"
#include "amb/signal_recorder.hpp"
#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "stats/fit_measures.hpp"

namespace ambstudio::amb {
namespace {

constexpr double kBaseRate = 1e6;  // internal recording rate, as in the reference (section 3.5)
constexpr double kBasePeriod = 1.0 / kBaseRate;  // (a multiplication per sample instead of a division)

// SUNDIALS resources, freed in reverse order.
struct Integrator {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, abstol = nullptr, step_end = nullptr;
  void* mem = nullptr;
  ~Integrator() {
    if (mem) ERKStepFree(&mem);
    if (step_end) N_VDestroy(step_end);
    if (abstol) N_VDestroy(abstol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void check(int flag, const char* call) {
  if (flag < 0) throw NumericalFailure(std::string("ARKODE ") + call + " failed with flag " + std::to_string(flag));
}

std::string vector_text(const Eigen::VectorXd& v) {
  std::string s;
  for (Eigen::Index k = 0; k < v.size(); ++k) s += (k ? ", " : "") + format_number(v(k));
  return "(" + s + ")";
}

// The message of the non-finite guard (DESIGN.md: a non-finite state is a numerical failure), naming the
// time and the state, part by part.
std::string diverged_at(double t, const PlantState& y, const char* what) {
  return "the simulation diverged at t = " + format_number(t) + " s: the " + what +
         " is not finite (state: magnet fluxes " + vector_text(fluxes(y)) + " Wb, position " +
         vector_text(position(y)) + " m, velocity " + vector_text(velocity(y)) +
         " m/s); the parameters are outside what the model resolves";
}

// The hybrid system, wired from its parts like a diagram: position sensors (and the DCM estimator) →
// position controller → amplifiers with their PWM period → the magnetic plant, integrated by ARKODE; the
// recorder samples all of it. Run itself owns the integration between the switching edges.
class Run {
 public:
  Run(const SystemParameters& p, const SimulationOptions& o, SignalSink& sink)
      : p_(p), o_(o), sink_(sink), plant_(p, o.plant), dynamics_(plant_.make_context()),
        record_context_(plant_.make_context()), Tsw_(1.0 / p.switching_frequency),
        ratio_(static_cast<int>(std::lround(p.switching_frequency / p.control_frequency))),
        controller_(make_position_controller(p, o.controller.get())), amplifiers_(p), sensors_(p, kBaseRate, o.seed),
        dcm_(p, o.dcm),
        recorder_(p, o.signals, o.output_rate_hz,
                  {&reference_, &command_, &amplifiers_.current_reference(), &amplifiers_.duty(), &dcm_}) {
    edge_fuzz_ = 1e-9 * Tsw_;
  }

  SimulationSummary execute();

 private:
  void require_resolved_time_constant() const;
  // Rotating imbalance force F (cos 2πft, sin 2πft).
  Eigen::Vector2d imbalance(double t) const {
    if (p_.imbalance_force == 0) return Eigen::Vector2d::Zero();
    const double a = 2 * M_PI * p_.rotation_speed * t;
    return p_.imbalance_force * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  PlantState derivative(double t, const PlantState& y, const Eigen::Vector4d& v) {
    PlantState d = plant_.derivative(dynamics_, y, v, imbalance(t));
    if (o_.hold_rotor) position(d).setZero(), velocity(d).setZero();
    return d;
  }
  // The coil voltages the right-hand side sees at t. ARKODE is not restarted at an edge: its step ends on
  // it, and its last stage there, which is also the next step's first stage (FSAL), must see the edge's new
  // level. ARKODE lands within a few ulp of the edge, hence the fuzz, which is far above that (≈ 1e-16 s)
  // and far below any interval between edges.
  Eigen::Vector4d voltage_at(double t) const { return pwm_.voltage(t + edge_fuzz_); }
  // The Hermite pieces need f at both ends of every step, with the step's own voltages and hysteresis
  // memory. ARKODE has just evaluated f there (its FSAL stage), but at an edge with the new voltages, and
  // at a period's end with the next period's memory (see MemoryCarry): dφ/dt is affine in both, with
  // constant slopes (MagneticPlant::flux_rate_per_volt, flux_rate_per_memory), so the left limit follows
  // exactly.
  struct Evaluation {
    PlantState y, f;
    Eigen::Vector4d v, memory;
  };
  PlantState derivative_on_interval(double t, const PlantState& y, const Eigen::Vector4d& v) {
    for (const Evaluation& e : recent_)
      if (e.y == y) {
        PlantState f = e.f;
        fluxes(f) += plant_.flux_rate_per_volt() * (v - e.v) +
                       plant_.flux_rate_per_memory() * (dynamics_.hysteresis - e.memory);
        return f;
      }
    ++piece_derivatives_;
    return derivative(t, y, v);
  }
  // The hysteresis memory moves over a period (see integrate_period), so the right-hand side changes at
  // the next period's start. ARKODE is not restarted there: its FSAL stage at the period's end, the next
  // period's first stage, takes the memory moved up to that stage's own state, which is what the period
  // ends in (checked bit for bit; otherwise ARKODE restarts). The comparators' root functions see the
  // memory's step of the current (≪ 1 mA) at the period start, where every coil is at −V: a root found
  // there does not trip (see trips).
  struct MemoryCarry {
    bool armed = false;
    double time = 0;                                   ///< the period's end
    Eigen::Vector4d memory = Eigen::Vector4d::Zero();  ///< memory and magnet fluxes at the last edge so far
    Eigen::Vector4d flux = Eigen::Vector4d::Zero();
    bool evaluated = false;  ///< the right-hand side was evaluated at `time`; its last state there
    PlantState y = PlantState::Zero();
    Eigen::Vector4d moved = Eigen::Vector4d::Zero();   ///< the memory moved to it (then: the period's end)
  };
  bool carries_memory_at(double t) const { return carry_.armed && t >= carry_.time - edge_fuzz_; }
  // The memory at the last edge so far, moved on to state y's fluxes.
  Eigen::Vector4d memory_moved_to(const PlantState& y) const {
    return plant_.moved_hysteresis(carry_.memory, carry_.flux, fluxes(y));
  }
  // y is at an edge: the memory moves there.
  void move_memory_to(const PlantState& y) { carry_.memory = memory_moved_to(y), carry_.flux = fluxes(y); }
  const Eigen::Vector4d& carried_memory(const PlantState& y) {
    carry_.evaluated = true, carry_.y = y;
    carry_.moved = memory_moved_to(y);
    return carry_.moved;
  }
  static int rhs(double t, N_Vector y, N_Vector ydot, void* self) {
    auto* r = static_cast<Run*>(self);
    try {
      const Eigen::Map<const PlantState> state(NV_DATA_S(y));
      if (!state.allFinite()) {  // the non-finite guard: stop at once, never evaluate the plant on it
        r->divergence_ = diverged_at(t, state, "state");
        return -1;
      }
      const Eigen::Vector4d v = r->voltage_at(t);
      PlantState f = r->derivative(t, state, v);
      if (!f.allFinite()) {  // recoverable: a smaller trial step may stay finite
        r->divergence_ = diverged_at(t, state, "derivative");
        return 1;
      }
      Eigen::Vector4d memory = r->dynamics_.hysteresis;
      if (r->carries_memory_at(t)) {
        memory = r->carried_memory(state);
        fluxes(f) += r->plant_.flux_rate_per_memory() * (memory - r->dynamics_.hysteresis);
      }
      r->recent_[r->next_recent_++ % r->recent_.size()] = {state, f, v, memory};
      Eigen::Map<PlantState>(NV_DATA_S(ydot)) = f;
    } catch (const NumericalFailure&) {
      return 1;  // recoverable: the step is retried smaller (the rotor cannot pass the retainer anyway)
    }
    return 0;
  }
  // Root functions (state-dependent events): the overcurrent comparators of the four coils, limit − i_m
  // (if a current limit is set), then the retainer contact, clearance − |(x, y)| (while watched). ARKODE
  // evaluates them at its step's end, which for the comparators must be the current of the step's own
  // voltages, before an edge's jump (the eddy branch's share of the voltage step): a pulse's turn-off
  // edge would otherwise pull a current that passed the limit during the step back below it, and the trip
  // would be missed.
  static int roots(double t, N_Vector y, double* g, void* self) {
    auto* r = static_cast<Run*>(self);
    const Eigen::Map<const PlantState> s(NV_DATA_S(y));
    int k = 0;
    if (r->comparators_) {
      try {
        const Eigen::Vector4d i = r->plant_.outputs(r->dynamics_, s, r->pwm_.voltage(t - r->edge_fuzz_)).current;
        for (int m = 0; m < kMagnets; ++m) g[k++] = r->p_.amplifier_current_limit - i(m);
      } catch (const NumericalFailure&) {
        return -1;
      }
    }
    if (r->watching_retainer_) g[k++] = r->p_.retainer_clearance - std::sqrt(radial_squared(s));
    return 0;
  }

  void setup_integrator(const PlantState& s);
  double injection_at(double t, int channel) const;
  void control_step(double t, const PlantState& s);
  void reset(double t, const PlantState& y);
  void watch_retainer(const PlantState& s);
  void set_root_functions();
  using RootsFound = std::array<int, kMagnets + 1>;
  bool trips(int magnet, double t) const;
  void locate_trip(const RootsFound& found, double t0, const PlantState& y0, const PlantState& f0,
                   const Eigen::Vector4d& v, double& t, PlantState& y);
  bool handle_roots(const RootsFound& found, double t, PlantState& y);
  bool integrate_interval(double stop, double& t, PlantState& y);
  bool integrate_period(double t_end, double& t, PlantState& y);
  void after_period(double t_reached, bool stopped, long total_samples, long& next_sample);
  void record(double t);

  const SystemParameters& p_;
  const SimulationOptions& o_;
  SignalSink& sink_;
  // The plant, with a context for the dynamics (right-hand side, amplifier samples, DCM ripple) and one for
  // the record: the network's expansion points follow the evaluations, so the record has its own and what
  // is recorded cannot change the dynamics (both keep the same hysteresis memory).
  MagneticPlant plant_;
  PlantContext dynamics_, record_context_;
  double Tsw_;
  int ratio_;
  std::unique_ptr<PositionController> controller_;
  AmplifierBank amplifiers_;
  PwmPeriod pwm_;                 ///< the current switching period
  double edge_fuzz_ = 0;           ///< see voltage_at()
  bool restart_ = true;            ///< the right-hand side or the root functions changed: restart ARKODE
  bool watching_retainer_ = false; ///< the contact root function is active
  bool comparators_ = false;       ///< the overcurrent comparators' root functions are active
  DenseTrajectory trajectory_;     ///< the current period's steps
  long piece_derivatives_ = 0;     ///< right-hand sides evaluated for the Hermite pieces' ends
  std::string divergence_;  ///< why the right-hand side last refused a state (see diverged_at)
  std::array<Evaluation, 4> recent_;
  std::size_t next_recent_ = 0;
  MemoryCarry carry_;
  bool memory_carried_ = false;    ///< ARKODE's stage at the last period's end took the memory it ends in
  Eigen::Vector2d reference_ = Eigen::Vector2d::Zero();  ///< position references [m] (held)
  Eigen::Vector2d command_ = Eigen::Vector2d::Zero();    ///< current commands [A] (held)
  PositionSensors sensors_;
  DcmEstimator dcm_;
  SignalRecorder recorder_;
  Integrator in_;
  SimulationSummary summary_;
};

double Run::injection_at(double t, int channel) const {
  if (o_.injection.size() == 0) return 0.0;
  const auto k = static_cast<Eigen::Index>(std::floor(t * o_.injection_rate_hz + 1e-9));
  if (k < 0 || k >= o_.injection.rows()) return 0.0;
  return o_.injection(k, std::min<Eigen::Index>(channel, o_.injection.cols() - 1));
}

// Position controller sample: reference and measurement (with injections), then differential driving.
void Run::control_step(double t, const PlantState& s) {
  Eigen::Vector2d inj(0, 0);
  const bool on_x = o_.axis != InjectionAxis::Y, on_y = o_.axis != InjectionAxis::X;
  if (on_x) inj.x() = injection_at(t, 0);
  if (on_y) inj.y() = injection_at(t, o_.axis == InjectionAxis::XY ? 1 : 0);
  reference_ = o_.point == InjectionPoint::Reference ? inj : Eigen::Vector2d::Zero();
  Eigen::Vector2d measured = sensors_.reading(s);
  if (p_.dcm_self_sensing) measured.y() = dcm_.position_estimate();  // the y sensor is replaced by the DCM
  if (o_.point == InjectionPoint::Output) measured += inj;
  command_ = controller_->update(reference_, measured);
  if (!command_.allFinite())
    throw NumericalFailure("position controller: its output (u_x, u_y) = (" + std::to_string(command_.x()) + ", " +
                           std::to_string(command_.y()) + ") A is not finite at t = " + std::to_string(t) + " s (" +
                           controller_->description() + ")");
  if (o_.point == InjectionPoint::ControllerOutput) command_ += inj;
  amplifiers_.command(command_);
}

// The sample at t, whose state is in the recorder's state().
void Run::record(double t) {
  const PlantState& s = recorder_.state();
  if (recorder_.needs_voltages()) recorder_.set_voltage(pwm_.voltage(t));
  if (recorder_.needs_outputs()) recorder_.set_outputs(plant_.outputs(record_context_, s, recorder_.voltage()));
  sensors_.sample(s);
  recorder_.push();
}

void Run::setup_integrator(const PlantState& s) {
  check(SUNContext_Create(nullptr, &in_.ctx), "SUNContext_Create");
  in_.y = N_VNew_Serial(kPlantStates, in_.ctx);
  in_.abstol = N_VNew_Serial(kPlantStates, in_.ctx);
  in_.step_end = N_VNew_Serial(kPlantStates, in_.ctx);
  // Fused vector operations (one loop per linear combination instead of one per term), with loops of the
  // plant's fixed length; ARKODE's work vectors are clones of y and inherit them.
  check(N_VEnableFusedOps_Serial(in_.y, SUNTRUE), "N_VEnableFusedOps_Serial");
  FixedLengthVectorOps<kPlantStates>::install(in_.y);
  double* tol = N_VGetArrayPointer(in_.abstol);
  const double phi_scale = std::abs(s(0)) > 0 ? std::abs(s(0)) : 1e-4;
  for (int k = 0; k < 4; ++k) tol[k] = o_.relative_tolerance * phi_scale;
  tol[4] = tol[5] = o_.relative_tolerance * p_.retainer_clearance;
  tol[6] = tol[7] = o_.relative_tolerance * p_.retainer_clearance * p_.control_frequency;
  std::copy(s.data(), s.data() + kPlantStates, NV_DATA_S(in_.y));
  in_.mem = ERKStepCreate(&Run::rhs, 0.0, in_.y, in_.ctx);
  if (!in_.mem) throw NumericalFailure("ARKODE ERKStepCreate failed");
  check(ERKStepSetUserData(in_.mem, this), "ERKStepSetUserData");
  check(ERKStepSVtolerances(in_.mem, o_.relative_tolerance, in_.abstol), "ERKStepSVtolerances");
  check(ERKStepSetTableNum(in_.mem, ARKODE_BOGACKI_SHAMPINE_4_2_3), "ERKStepSetTableNum");
  check(ERKStepSetMaxNumSteps(in_.mem, 100000), "ERKStepSetMaxNumSteps");
  comparators_ = p_.amplifier_current_limit > 0;
  if (comparators_) set_root_functions();
  watch_retainer(s);
  char steps[64];
  if (o_.fixed_step > 0) std::snprintf(steps, sizeof steps, "fixed steps <= %g us", o_.fixed_step * 1e6);
  else std::snprintf(steps, sizeof steps, "adaptive steps, rtol %g", o_.relative_tolerance);
  summary_.method = std::string("ARKODE ERKStep, Bogacki-Shampine 3(2), steps ending on every switching edge, ") + steps;
}

// The contact root function is watched only while the retainer is within reach: beyond half the clearance,
// or closer than four periods at the present speed. Far from it ARKODE's root checks (≈ 4 % of a run) are
// switched off; the rotor cannot cover the remaining distance within one switching period.
void Run::watch_retainer(const PlantState& s) {
  const double r = std::sqrt(radial_squared(s)), speed = velocity(s).norm();
  const bool near = r > 0.5 * p_.retainer_clearance || 4 * speed * Tsw_ > p_.retainer_clearance - r;
  if (near == watching_retainer_) return;
  watching_retainer_ = near;
  set_root_functions();
}

// ARKODE evaluates new root functions at the start of an integration only (its initial setup), so a
// change takes a restart.
void Run::set_root_functions() {
  const int n = (comparators_ ? kMagnets : 0) + (watching_retainer_ ? 1 : 0);
  check(ERKStepRootInit(in_.mem, n, n > 0 ? &Run::roots : nullptr), "ERKStepRootInit");
  restart_ = true;
  if (n == 0) return;
  // A comparator trips on a rising current (limit − i falling); contact in either direction.
  std::array<int, kMagnets + 1> direction;
  direction.fill(-1);
  if (watching_retainer_) direction[n - 1] = 0;
  check(ERKStepSetRootDirection(in_.mem, direction.data()), "ERKStepSetRootDirection");
}

// A comparator's root trips it during its coil's +V pulse, from the pulse's first instant on (a current
// that the turn-on edge's jump lifts past the limit trips at the edge; ARKODE's time there may lie an ulp
// before it).
bool Run::trips(int m, double t) const { return pwm_.on(m) - edge_fuzz_ <= t && t < pwm_.off(m); }

// ARKODE locates roots on its dense output, which ERKStep caps at the method's order minus one (a quadratic
// for BS3), so a comparator's event state there is off by O(h³), and a run with many trips converges only
// as h². The event is located again on the step's cubic Hermite piece, O(h⁴) like the record: regula falsi
// (Illinois) on limit − i between the step's start and its end, where ARKODE found the sign change.
void Run::locate_trip(const RootsFound& found, double t0, const PlantState& y0, const PlantState& f0,
                      const Eigen::Vector4d& v, double& t, PlantState& y) {
  int m = 0;
  while (m < kMagnets && !(found[m] != 0 && trips(m, t))) ++m;
  if (m == kMagnets) return;
  double t1 = t;
  check(ERKStepGetCurrentTime(in_.mem, &t1), "ERKStepGetCurrentTime");
  check(ERKStepGetDky(in_.mem, t1, 0, in_.step_end), "ERKStepGetDky");  // the step's end itself
  const PlantState y1 = Eigen::Map<const PlantState>(NV_DATA_S(in_.step_end));
  DenseTrajectory step;
  step.add({t0, t1, y0, y1, f0, derivative_on_interval(t1, y1, v)});
  const auto g = [&](double s) { return p_.amplifier_current_limit - plant_.outputs(dynamics_, step.at(s), v).current(m); };
  double a = t0, b = t1, ga = g(a), gb = g(b);
  if (!(ga > 0 && gb <= 0)) return;  // the edge's jump (see trips): ARKODE's root stands
  for (int k = 0, side = 0; k < 60 && b - a > 1e-12 * Tsw_; ++k) {
    const double c = (a * gb - b * ga) / (gb - ga), gc = g(c);
    if (gc > 0) {
      a = c, ga = gc;
      if (side == 1) gb *= 0.5;  // Illinois: the retained end's value halved
      side = 1;
    } else {
      b = c, gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    }
    if (gc == 0) break;
  }
  t = b, y = step.at(b);  // the first instant at the limit (g ≤ 0)
}

// At a root: a comparator that trips (see trips) ends its coil's pulse there (cycle-by-cycle current
// limiting; the voltage changes, so ARKODE restarts). Contact is delevitation: the run stops, or
// the rotor is put back just inside the retainer, its outward velocity removed. Returns true if the run
// stops.
bool Run::handle_roots(const RootsFound& found, double t, PlantState& y) {
  bool restart = false;
  if (comparators_)
    for (int m = 0; m < kMagnets; ++m)
      if (found[m] != 0 && trips(m, t)) pwm_.off(m) = std::max(t, pwm_.on(m)), ++summary_.comparator_events, restart = true;
  if (restart) move_memory_to(y);  // the pulse's new end is an edge for the hysteresis memory too
  if (watching_retainer_ && found[(comparators_ ? kMagnets : 0)] != 0) {
    if (summary_.levitated) summary_.levitated = false, summary_.delevitation_time = t;
    if (o_.on_contact == ContactBehaviour::Stop) return true;
    // On the circle just inside the retainer, the outward velocity removed.
    const Eigen::Vector2d normal = position(y) / std::sqrt(radial_squared(y));
    position(y) = normal * p_.retainer_clearance * (1 - 1e-9);
    const double outward = velocity(y).dot(normal);
    if (outward > 0) velocity(y) -= outward * normal;
    restart = true;
  }
  if (restart) reset(t, y);
  return false;
}

void Run::reset(double t, const PlantState& y) {
  std::copy(y.data(), y.data() + kPlantStates, NV_DATA_S(in_.y));
  check(ERKStepReset(in_.mem, t, in_.y), "ERKStepReset");
  ++summary_.restarts;
}

// Integrates from t to `stop` (an edge or the period's end; the right-hand side is smooth in between) one
// ARKODE step at a time, keeping every step as a Hermite piece. Returns true if the run stops at retainer
// contact (see handle_roots).
bool Run::integrate_interval(double stop, double& t, PlantState& y) {
  if (stop - t <= edge_fuzz_) return false;
  if (restart_) reset(t, y), restart_ = false;
  const bool fixed = o_.fixed_step > 0;
  if (!fixed) {
    // The dynamics between edges are smooth and slow compared with a switching period: try the whole
    // interval as the next step (error control still rejects it if too long).
    check(ERKStepSetStopTime(in_.mem, stop), "ERKStepSetStopTime");
    check(ERKStepSetInitStep(in_.mem, stop - t), "ERKStepSetInitStep");
  }
  ++summary_.segments;
  Eigen::Vector4d v = voltage_at(0.5 * (t + stop));
  PlantState f = derivative_on_interval(t, y, v);
  while (t < stop - edge_fuzz_) {
    if (fixed) {
      // Equal fixed steps ending on the edge, measured from ARKODE's own time: ARKODE skips the error
      // estimate and step adaptation, and without a stop time it returns its step's end as it is (a stop
      // time costs an interpolation there, ≈ 7 % of a run).
      double now = t;
      check(ERKStepGetCurrentTime(in_.mem, &now), "ERKStepGetCurrentTime");
      const double steps = std::max(1.0, std::ceil((stop - now) / o_.fixed_step - 1e-9));
      check(ERKStepSetFixedStep(in_.mem, (stop - now) / steps), "ERKStepSetFixedStep");
    }
    double tret = t;
    const int flag = ERKStepEvolve(in_.mem, stop, in_.y, &tret, ARK_ONE_STEP);
    if (flag < 0 && !divergence_.empty()) throw NumericalFailure(divergence_);
    check(flag, "ERKStepEvolve");
    ++summary_.steps;
    PlantState y_new = Eigen::Map<const PlantState>(NV_DATA_S(in_.y));
    RootsFound found{};
    if (flag == ARK_ROOT_RETURN) {
      check(ERKStepGetRootInfo(in_.mem, found.data()), "ERKStepGetRootInfo");
      if (comparators_) locate_trip(found, t, y, f, v, tret, y_new);
    }
    const PlantState f_new = derivative_on_interval(tret, y_new, v);
    trajectory_.add({t, tret, y, y_new, f, f_new});
    t = tret, y = y_new, f = f_new;
    if (flag != ARK_ROOT_RETURN) continue;
    const long restarts = summary_.restarts;
    if (handle_roots(found, t, y)) return true;
    if (summary_.restarts == restarts) continue;
    if (!fixed) check(ERKStepSetStopTime(in_.mem, stop), "ERKStepSetStopTime");
    v = voltage_at(0.5 * (t + stop));
    f = derivative_on_interval(t, y, v);
  }
  t = stop;  // ARKODE returns the stop time itself
  return false;
}

// One switching period (or its part up to t_end): one interval per edge. ARKODE goes on across the edges
// (see voltage_at) and into the next period with the moved hysteresis memory (see MemoryCarry); it is
// restarted at a period start only where an edge lies on it or the memory could not be carried.
bool Run::integrate_period(double t_end, double& t, PlantState& y) {
  trajectory_.clear();
  if ((p_.hysteresis && !memory_carried_) || voltage_at(t) != Eigen::Vector4d::Constant(-p_.supply_voltage))
    restart_ = true;
  memory_carried_ = false;
  // The hysteresis memory moves along the magnet fluxes at the edges, where their extremes are.
  carry_.memory = dynamics_.hysteresis, carry_.flux = fluxes(y);
  for (const double edge : pwm_.sorted_edges()) {
    if (edge >= t_end) break;
    if (edge <= t) continue;
    if (integrate_interval(edge, t, y)) return true;
    move_memory_to(y);
  }
  carry_.armed = p_.hysteresis, carry_.time = t_end, carry_.evaluated = false;
  const bool stopped = integrate_interval(t_end, t, y);
  memory_carried_ = carry_.armed && !stopped && carry_.evaluated && carry_.y == y;
  if (!memory_carried_) carry_.moved = memory_moved_to(y);
  carry_.armed = false;
  return stopped;
}

// What is evaluated on the finished period's trajectory: the 1 MHz samples in [t0, t_reached) (up to
// and including t_reached when the run stops there) and the DCM ripple; then the hysteresis memory the
// period ends in (integrate_period) takes over, for the recorder as well.
void Run::after_period(double t_reached, bool stopped, long total_samples, long& next_sample) {
  constexpr double eps = 1e-12;
  while (next_sample < total_samples) {
    const double ts = double(next_sample) * kBasePeriod;
    if (stopped ? ts > t_reached + eps : ts >= t_reached - eps) break;
    if (recorder_.needs_outputs()) recorder_.state() = trajectory_.at(ts);
    else recorder_.state().tail<4>() = trajectory_.segment_at<kMagnets, 4>(ts);  // position and velocity only
    record(ts);
    ++next_sample;
  }
  if (dcm_.measuring()) dcm_.measure(plant_, dynamics_, trajectory_, pwm_, t_reached);
  if (p_.hysteresis && !stopped) dynamics_.hysteresis = record_context_.hysteresis = carry_.moved;
}

// An explicit method with fixed steps is stable only for steps below about twice the fastest time constant;
// the coils' L/R (L = N² · P(0, 0), the centred network's smallest self-inductance) must stay above the step.
void Run::require_resolved_time_constant() const {
  if (o_.fixed_step <= 0 || p_.coil_resistance <= 0) return;
  const double n = p_.turns_per_magnet();
  const double tau = n * n * plant_.network().permeance(0, 0).diagonal().minCoeff() / p_.coil_resistance;
  require(tau >= o_.fixed_step, "system: keys 'coil_resistance'/'coil_turns'",
          "the coils' electrical time constant L/R = " + format_number(tau) + " s is shorter than the integrator's " +
              format_number(o_.fixed_step) + " s step: the model cannot resolve it (fewer ohms or more turns)");
}

SimulationSummary Run::execute() {
  require(std::abs(ratio_ * p_.control_frequency - p_.switching_frequency) < 1e-6 * p_.switching_frequency,
          "system: control_frequency", "the switching frequency must be an integer multiple of it");
  require(o_.duration > 0 && std::isfinite(o_.duration) && o_.duration * p_.switching_frequency < 1e12,
          "simulation duration", "must be a positive number of seconds, fewer than 10^12 switching periods");
  require(o_.output_rate_hz >= 1 && o_.output_rate_hz <= kBaseRate, "output rate", "must lie in [1 Hz, 1 MHz]");
  const double factor_d = kBaseRate / o_.output_rate_hz;
  const int factor = static_cast<int>(std::lround(factor_d));
  require(std::abs(factor - factor_d) < 1e-9 * factor_d, "output rate", "must divide 1 MHz by an integer");
  require(o_.fixed_step >= 0 && std::isfinite(o_.fixed_step), "fixed step", "must be >= 0 s (0 = adaptive steps)");
  require(o_.relative_tolerance > 0 && o_.relative_tolerance < 1, "relative tolerance", "must lie in (0, 1)");
  require(o_.rotor_position.allFinite(), "rotor position", "must be finite");
  require_resolved_time_constant();
  require(o_.injection.size() == 0 || o_.injection_rate_hz > 0, "injection", "needs its sampling rate");
  require(o_.injection.size() == 0 || o_.axis != InjectionAxis::XY || o_.injection.cols() == 2, "injection",
          "axis xy needs a two-channel excitation");

  const auto wall_start = std::chrono::steady_clock::now();
  recorder_.start(kBaseRate, factor, sink_);

  PlantState y = plant_.state_with_currents(o_.rotor_position.x(), o_.rotor_position.y(),
                                            Eigen::Vector4d::Constant(p_.bias_current));
  setup_integrator(y);
  const long periods = std::lround(std::ceil(o_.duration / Tsw_ - 1e-9));
  const long total_samples = std::lround(o_.duration * kBaseRate);
  long next_sample = 0;  // index of the next 1 MHz sample to record
  double t = 0.0;
  bool stopped = false;
  const Eigen::Vector4d low = Eigen::Vector4d::Constant(-p_.supply_voltage);
  for (long k = 0; k < periods && !stopped; ++k) {
    const double t0 = k * Tsw_;
    dcm_.begin_period(k);
    if (k % ratio_ == 0) control_step(t0, y);
    const Eigen::Vector4d i_start = plant_.coil_current(plant_.magnetizing_current(dynamics_, y), low);  // sampled by the amplifiers
    if (!i_start.allFinite()) throw NumericalFailure(diverged_at(t0, y, "coil current"));  // NaN duties break the edge order
    const Eigen::Vector4d& duty = amplifiers_.update_duties(i_start, dcm_.measuring());
    // Dead time: with positive current the bridge's turn-on edge comes late (the diodes keep −V).
    const Eigen::Vector4d dead = (i_start.array() > 0).select(Eigen::Vector4d::Constant(p_.amplifier_dead_time), 0.0);
    pwm_ = PwmPeriod::centre_aligned(t0, Tsw_, p_.supply_voltage, duty, dead);
    watch_retainer(y);
    stopped = integrate_period(std::min((k + 1) * Tsw_, o_.duration), t, y);
    if (!y.allFinite()) throw NumericalFailure(diverged_at(t, y, "state"));
    after_period(t, stopped, total_samples, next_sample);
    if (o_.progress && k % 2000 == 0) o_.progress(double(k) / periods, "simulating");
    if (k % 256 == 0) o_.cancel.throw_if_cancelled();
  }
  recorder_.finish();
  sink_.end();
  long nfe = 0;
  ERKStepGetNumRhsEvals(in_.mem, &nfe);
  summary_.rhs_evaluations = nfe + piece_derivatives_;
  summary_.network = dynamics_.statistics;
  summary_.controller = controller_->description();
  summary_.samples = recorder_.written();
  summary_.max_radial_m = recorder_.max_radial_m();
  summary_.dcm = dcm_.calibration();
  summary_.simulated_time = t;
  summary_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  summary_.realtime_factor = summary_.wall_time > 0 ? t / summary_.wall_time : 0;
  return summary_;
}

}  // namespace

namespace {

std::vector<RecordedSignal> signal_table(bool dcm) {
  using S = SignalSource;
  std::vector<RecordedSignal> t = {{"x", "m", S::RotorState, 0},       {"y", "m", S::RotorState, 1},
                                   {"vx", "m/s", S::RotorState, 2},    {"vy", "m/s", S::RotorState, 3},
                                   {"ref_x", "m", S::Reference, 0},    {"ref_y", "m", S::Reference, 1},
                                   {"u_x", "A", S::CurrentCommand, 0}, {"u_y", "A", S::CurrentCommand, 1}};
  const auto per_magnet = [&](const std::string& base, const char* unit, SignalSource source) {
    for (int m = 0; m < kMagnets; ++m) t.push_back({base + std::to_string(m + 1), unit, source, m});
  };
  per_magnet("i_ref", "A", S::CurrentReference);
  per_magnet("v", "V", S::CoilVoltage);
  per_magnet("duty", "1", S::Duty);
  if (dcm) t.insert(t.end(), {{"dcm_i_max", "A", S::DcmEstimate, 0}, {"dcm_b_hat", "T", S::DcmEstimate, 1},
                              {"y_dcm", "m", S::DcmEstimate, 2}});
  per_magnet("i", "A", S::PlantOutput);  // the plant's outputs: currents, force, pole flux densities
  t.push_back({"force_x", "N", S::PlantOutput, kMagnets});
  t.push_back({"force_y", "N", S::PlantOutput, kMagnets + 1});
  for (int k = 0; k < kPoles; ++k) t.push_back({"B" + std::to_string(k + 1), "T", S::PlantOutput, kMagnets + 2 + k});
  return t;
}

}  // namespace

const std::vector<RecordedSignal>& recorded_signals(const SystemParameters& system) {
  static const std::vector<RecordedSignal> sensed = signal_table(false), dcm = signal_table(true);
  return system.dcm_self_sensing ? dcm : sensed;
}

std::vector<std::string> recorded_signal_names(const SystemParameters& system) {
  std::vector<std::string> n;
  for (const RecordedSignal& s : recorded_signals(system)) n.push_back(s.name);
  return n;
}

DcmCalibration calibrate_dcm(const SystemParameters& system) {
  SystemParameters p = system;
  p.controller = "pid", p.kp = p.ki = p.kd = 0;  // controllers off: the current commands are set directly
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
      o.signals = {"dcm_b_hat", "dcm_i_max"};
      TimeSeriesSink sink;
      Run run(p, o, sink);
      run.execute();
      // Settled: the second half of the run.
      const io::TimeSeries& r = sink.record();
      const Eigen::Index n = r.samples();
      rows.push_back({y, r.signal("dcm_b_hat").tail(n / 2).mean(), r.signal("dcm_i_max").tail(n / 2).mean()});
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

void TimeSeriesSink::begin(const io::TimeSeries& layout) {
  record_ = layout;
  rows_.clear();
}

void TimeSeriesSink::write(const double* row) { rows_.insert(rows_.end(), row, row + record_.names.size()); }

void TimeSeriesSink::end() {
  const auto columns = static_cast<Eigen::Index>(record_.names.size());
  const Eigen::Index rows = columns == 0 ? 0 : Eigen::Index(rows_.size()) / columns;
  record_.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      rows_.data(), rows, columns);
  std::vector<double>().swap(rows_);
}

}  // namespace ambstudio::amb
