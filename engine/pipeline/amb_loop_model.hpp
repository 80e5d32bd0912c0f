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

struct AmbLoopOptions {
  /// Also output, after x and y, the subsystems' own signals (section 4.4.2 step 2 records them): u_x, u_y (the
  /// controller's output plus r2) and, self-sensing, i1…i4 and y_dcm.
  bool subsystem_signals = false;
};

/// The closed loop with inputs r1_x, r1_y (injection point 1, m), r2_x, r2_y (point 2, A) and outputs x, y
/// [m]. A block's ports beyond the ones the loop wires (the controller's e_x, e_y → u_x, u_y, the amplifier's
/// u_x, u_y, x, y → i1…i4, the plant's i1…i4 or u_x, u_y → x, y, the DCM module's i1, y → y_dcm) are an
/// uncertainty's w and z: they become the loop's first inputs and outputs, block by block in the order
/// controller, amplifier, plant, DCM module (controller_uncertainty.hpp, dynamic_uncertainty.hpp). Every model
/// must be discrete with the controller's Ts. InvalidInput for missing ports or a self-sensing set without both
/// amplifier and DCM model; NumericalFailure for a singular algebraic loop.
lti::StateSpace close_amb_loop(const AmbLoopModels& models, const AmbLoopOptions& options = {});

}  // namespace ambstudio::pipeline
