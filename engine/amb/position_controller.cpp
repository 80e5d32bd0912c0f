#include "amb/position_controller.hpp"

#include <cmath>

#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "io/model_file.hpp"

namespace ambstudio::amb {

PidController::PidController(double kp, double ki, double kd, double sample_period_s)
    : kp_(kp), ki_(ki), kd_(kd), T_(sample_period_s) {}

double PidController::update_axis(Axis& a, double e) const {
  a.integral += e * T_;
  const double derivative = a.started ? (e - a.previous) / T_ : 0.0;
  a.previous = e, a.started = true;
  return kp_ * e + ki_ * a.integral + kd_ * derivative;
}

Eigen::Vector2d PidController::update(const Eigen::Vector2d& r, const Eigen::Vector2d& y) {
  const double ux = update_axis(x_, r.x() - y.x());
  return {ux, update_axis(y_, r.y() - y.y())};
}

std::string PidController::description() const {
  return "PID per axis (backward differences): kp=" + std::to_string(kp_) + " A/m, ki=" + std::to_string(ki_) +
         " A/(m s), kd=" + std::to_string(kd_) + " A s/m";
}

lti::StateSpace pid_state_space(double kp, double ki, double kd, double T) {
  // Per axis the states [integral, previous e], or [previous e] alone for a PD (ki = 0), whose integral
  // would be a pole at z = 1 that nothing observes.
  const bool integral = ki != 0;
  const int per_axis = integral ? 2 : 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * per_axis, 2 * per_axis), B = Eigen::MatrixXd::Zero(2 * per_axis, 2),
                  C = Eigen::MatrixXd::Zero(2, 2 * per_axis), D = Eigen::MatrixXd::Zero(2, 2);
  std::vector<lti::Signal> states;
  for (int a = 0; a < 2; ++a) {
    const int previous = per_axis * a + per_axis - 1;
    const std::string axis = a == 0 ? "x" : "y";
    if (integral) {
      A(previous - 1, previous - 1) = 1, B(previous - 1, a) = T, C(a, previous - 1) = ki;
      states.push_back({"integral_" + axis, "m s"});
    }
    B(previous, a) = 1, C(a, previous) = -kd / T;
    D(a, a) = kp + ki * T + kd / T;
    states.push_back({"previous_e_" + axis, "m"});
  }
  lti::StateSpace s(A, B, C, D, T);
  s.set_inputs({{"e_x", "m"}, {"e_y", "m"}});
  s.set_outputs({{"u_x", "A"}, {"u_y", "A"}});
  s.set_states(states);
  return s;
}

StateSpaceController::StateSpaceController(const lti::StateSpace& model, double T, const std::string& where)
    : model_(model), x_(Eigen::VectorXd::Zero(model.num_states())), v_(model.num_inputs()) {
  require(model.is_discrete() && std::abs(model.Ts() - T) <= 1e-9 * T, where,
          "the controller must be discrete with Ts = 1/control_frequency = " + std::to_string(T) + " s, got Ts = " +
              std::to_string(model.Ts()) + " s (discretize it with c2d first)");
  const auto& out = model.outputs();
  require(model.num_outputs() == 2 && ((out[0].name == "u_x" && out[1].name == "u_y") || (out[0].name == "u_y" && out[1].name == "u_x")),
          where, "the controller needs exactly two outputs, named u_x and u_y");
  u_x_ = model.output_index("u_x"), u_y_ = model.output_index("u_y");
  const std::vector<std::pair<std::string, Port>> ports = {{"r_x", Port::RefX},      {"r_y", Port::RefY},
                                                           {"y_x", Port::MeasuredX}, {"y_y", Port::MeasuredY},
                                                           {"e_x", Port::ErrorX},    {"e_y", Port::ErrorY}};
  for (const auto& s : model.inputs()) {
    auto it = ports.begin();
    while (it != ports.end() && it->first != s.name) ++it;
    require(it != ports.end(), where,
            "controller input '" + s.name + "' is not a port (expected r_x, r_y, y_x, y_y, e_x or e_y)");
    inputs_.push_back(it->second);
  }
}

Eigen::Vector2d StateSpaceController::update(const Eigen::Vector2d& r, const Eigen::Vector2d& y) {
  for (std::size_t k = 0; k < inputs_.size(); ++k) {
    switch (inputs_[k]) {
      case Port::RefX: v_(k) = r.x(); break;
      case Port::RefY: v_(k) = r.y(); break;
      case Port::MeasuredX: v_(k) = y.x(); break;
      case Port::MeasuredY: v_(k) = y.y(); break;
      case Port::ErrorX: v_(k) = r.x() - y.x(); break;
      case Port::ErrorY: v_(k) = r.y() - y.y(); break;
    }
  }
  const Eigen::VectorXd u = model_.C() * x_ + model_.D() * v_;
  x_ = model_.A() * x_ + model_.B() * v_;
  return {u(u_x_), u(u_y_)};
}

std::string StateSpaceController::description() const {
  std::string in;
  for (const auto& s : model_.inputs()) in += (in.empty() ? "" : ",") + s.name;
  return "discrete state space: " + std::to_string(model_.num_states()) + " states, inputs " + in;
}

std::unique_ptr<PositionController> make_position_controller(const SystemParameters& p, const lti::StateSpace* model) {
  const double T = 1.0 / p.control_frequency;
  if (model) return std::make_unique<StateSpaceController>(*model, T, "controller");
  if (p.controller == "pid") return std::make_unique<PidController>(p.kp, p.ki, p.kd, T);
  return std::make_unique<StateSpaceController>(io::read_model(p.controller), T, p.controller);
}

}  // namespace ambstudio::amb
