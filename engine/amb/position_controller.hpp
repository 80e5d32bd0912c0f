#pragma once
// The digital position controller of the two radial axes, sampled at the system's control_frequency
// (reference section 2.1.2), as a part that can be swapped: the bundled decoupled PID of tables 2.1/2.2,
// or any discrete state-space controller (a μ-checked design, an identified one, a Monte Carlo sample).
// It has named ports like a Drake system block:
//   inputs  r_x, r_y  position references [m]      y_x, y_y  measured positions [m]
//           e_x, e_y  control errors r − y [m]
//   outputs u_x, u_y  current commands [A], added to/subtracted from the bias current (figure 2.3)
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "lti/state_space.hpp"

namespace ambstudio::amb {

struct SystemParameters;

class PositionController {
 public:
  virtual ~PositionController() = default;
  /// One control sample: the current commands (u_x, u_y) [A] for references r and measurements y [m].
  virtual Eigen::Vector2d update(const Eigen::Vector2d& reference, const Eigen::Vector2d& measured) = 0;
  /// What it is, for a run's summary ("PID kp=… ki=… kd=…", "state space: 4 states, inputs e_x,e_y").
  virtual std::string description() const = 0;
};

/// Decoupled PID per axis with backward differences (tables 2.1, 2.2; PD when ki = 0):
///   e[k] = r[k] − y[k],  u[k] = kp e[k] + ki T Σ e + kd (e[k] − e[k−1]) / T.
class PidController : public PositionController {
 public:
  PidController(double kp, double ki, double kd, double sample_period_s);
  Eigen::Vector2d update(const Eigen::Vector2d& reference, const Eigen::Vector2d& measured) override;
  std::string description() const override;

 private:
  struct Axis {
    double integral = 0, previous = 0;
    bool started = false;
  };
  double update_axis(Axis& a, double error) const;
  double kp_, ki_, kd_, T_;
  Axis x_, y_;
};

/// PidController as a discrete state space with inputs e_x, e_y and outputs u_x, u_y (for LTI loops: the
/// closed loop of figure 3.14, μ and Monte Carlo models): x = [T Σ_{j<k} e_j, e_{k−1}] per axis,
/// u = ki x1 − (kd/T) x2 + (kp + ki T + kd/T) e, x⁺ = [x1 + T e, e] (no x1 for a PD, ki = 0). It equals PidController from its second
/// sample on (PidController's first derivative term is 0, a start-up the LTI form does not have).
lti::StateSpace pid_state_space(double kp, double ki, double kd, double sample_period_s);

/// A discrete state-space controller x[k+1] = A x + B v, u = C x + D v (zero initial state), v stacking
/// the inputs the model names (any of r_x, r_y, y_x, y_y, e_x, e_y), outputs named u_x and u_y.
class StateSpaceController : public PositionController {
 public:
  /// Throws InvalidInput (prefixed by `where`) unless the model is discrete with Ts equal to
  /// `sample_period_s` (relative 1e-9), has outputs exactly u_x and u_y, and inputs among the ports.
  StateSpaceController(const lti::StateSpace& model, double sample_period_s, const std::string& where);
  Eigen::Vector2d update(const Eigen::Vector2d& reference, const Eigen::Vector2d& measured) override;
  std::string description() const override;

 private:
  enum class Port { RefX, RefY, MeasuredX, MeasuredY, ErrorX, ErrorY };
  lti::StateSpace model_;
  std::vector<Port> inputs_;
  int u_x_ = 0, u_y_ = 1;  ///< rows of the outputs u_x, u_y
  Eigen::VectorXd x_, v_;
};

/// The controller a run uses: `model` if given, else the system's choice (SystemParameters::controller:
/// "pid" = PidController from kp, ki, kd; otherwise a model file read as a StateSpaceController).
std::unique_ptr<PositionController> make_position_controller(const SystemParameters& system,
                                                             const lti::StateSpace* model);

}  // namespace ambstudio::amb
