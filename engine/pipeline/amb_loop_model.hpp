#pragma once
// The LTI closed loop of figure 3.14 from the known controller and the identified subsystems, wired by
// port name with lti::Diagram (algebraic loops included: the amplifier reads the plant's position, its
// implicit input, section 3.4):
//   e = r1 − [x; ŷ],  u = K e + r2,  i = P(u_x, u_y, x, y),  [x; y] = G i,  ŷ = S(i1[, y])   (self-sensing)
//   e = r1 − [x; y],  u = K e + r2,  [x; y] = G(u_x, u_y)                             (sensed: amplifier in G)
#include <optional>

#include "lti/state_space.hpp"

namespace ambstudio::pipeline {

struct AmbLoopModels {
  lti::StateSpace controller;  ///< inputs e_x, e_y [m], outputs u_x, u_y [A] (amb::pid_state_space)
  /// Self-sensing: inputs u_x, u_y, x, y, outputs i1…i4 (the power amplifiers with their implicit inputs).
  std::optional<lti::StateSpace> amplifier;
  /// Inputs i1…i4 (self-sensing) or u_x, u_y (sensed), outputs x, y.
  lti::StateSpace plant;
  /// Self-sensing: input i1 and optionally y (the position as an implicit input), output y_dcm (the DCM module).
  std::optional<lti::StateSpace> self_sensing;
};

/// The closed loop with inputs r1_x, r1_y (injection point 1, m), r2_x, r2_y (point 2, A) and outputs x, y
/// [m], after any other controller inputs and outputs (beside e_x, e_y, u_x, u_y), which become the loop's first
/// inputs and outputs (controller_uncertainty.hpp's w and z). Every model must be discrete with the controller's Ts. InvalidInput for missing ports or a
/// self-sensing set without both amplifier and DCM model; NumericalFailure for a singular algebraic loop.
lti::StateSpace close_amb_loop(const AmbLoopModels& models);

}  // namespace ambstudio::pipeline
