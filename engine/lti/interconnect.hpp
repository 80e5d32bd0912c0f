#pragma once
// Interconnections of StateSpace systems (MATLAB's series, parallel, append, feedback, lft).
// All of them are one operation: append the blocks, then close a static wiring u = E y + F w,
// which resolves algebraic loops by solving (I − D E) once (a clear error when it is singular).
#include "lti/state_space.hpp"

namespace ambstudio::lti {

/// The static wiring of appended blocks: block inputs u = E y + F w from block outputs y and external
/// inputs w; external outputs z = Gy y + Gu u + H w (Gu lets an output be a block's input signal).
struct Wiring {
  Eigen::MatrixXd E, F, Gy, Gu, H;
};

/// Closes `wiring` on the appended system. Throws NumericalFailure if I − D E is singular (an algebraic
/// loop with no solution) and InvalidInput if the wiring matrices do not fit.
StateSpace close_wiring(const StateSpace& appended, const Wiring& wiring);

/// Block-diagonal combination: inputs and outputs of a then b, states of a then b.
StateSpace append(const StateSpace& a, const StateSpace& b);
/// y = b(a(u)): a's outputs feed b's inputs (a.outputs == b.inputs in number).
StateSpace series(const StateSpace& a, const StateSpace& b);
/// y = a(u) + b(u).
StateSpace parallel(const StateSpace& a, const StateSpace& b);
/// y = a(u + sign·b(y)); sign = −1 is negative feedback.
StateSpace feedback(const StateSpace& a, const StateSpace& b, int sign = -1);
/// Lower LFT F_l(P, K): K closes the last K.outputs inputs and the last K.inputs outputs of P.
StateSpace lft_lower(const StateSpace& P, const StateSpace& K);
/// Upper LFT F_u(M, Δ): Δ closes the first Δ.outputs inputs and the first Δ.inputs outputs of M.
StateSpace lft_upper(const StateSpace& M, const StateSpace& Delta);

}  // namespace ambstudio::lti
