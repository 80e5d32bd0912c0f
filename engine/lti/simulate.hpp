#pragma once
// Linear simulation (MATLAB's lsim) of continuous and discrete StateSpace systems.
#include "lti/state_space.hpp"

namespace ambstudio::lti {

enum class InputHold {
  ZeroOrderHold,   ///< input constant between samples (exact for sampled-data inputs)
  FirstOrderHold,  ///< input linear between samples (exact for piecewise-linear inputs)
};

struct SimulationOptions {
  /// Sample spacing in seconds; for a discrete system 0 means its own Ts (any other value must equal Ts).
  double dt = 0.0;
  /// Initial state; empty = zero.
  Eigen::VectorXd x0;
  /// How a continuous system sees the input between samples; it is discretized exactly for that hold.
  InputHold hold = InputHold::ZeroOrderHold;
  /// Also return the state trajectory.
  bool keep_states = false;
};

struct SimulationResult {
  Eigen::MatrixXd y;  ///< samples × outputs
  Eigen::MatrixXd x;  ///< samples × states (only with keep_states)
  double dt = 0;      ///< sample spacing used
};

/// Simulates `sys` for the input u (samples × inputs). To get the internal signals of an interconnection,
/// build it with Diagram::BuildOptions::expose_internal_signals.
SimulationResult lsim(const StateSpace& sys, const Eigen::MatrixXd& u, const SimulationOptions& options = {});

}  // namespace ambstudio::lti
