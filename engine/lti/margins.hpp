#pragma once
// Classical gain and phase margins of a SISO open loop L (MATLAB's margin), for comparison with μ
// (reference appendix C, figure C.4).
#include "lti/state_space.hpp"

namespace ambstudio::lti {

struct MarginOptions {
  int grid_points = 4000;  ///< log grid that brackets the crossings before they are refined by bisection
};

struct StabilityMargins {
  double gain_margin = 0;         ///< smallest factor k > 1 with 1 + k·L(jω) = 0 on a phase crossover; +inf if none
  double phase_crossover_hz = 0;  ///< where that phase crossover (∠L = −180°) is
  double phase_margin_deg = 0;    ///< 180° + ∠L at the gain crossover |L| = 1 with the smallest margin; +inf if none
  double gain_crossover_hz = 0;
  bool closed_loop_stable = false;  ///< poles of L/(1 + L) inside the stability region
};

/// Margins of the negative-feedback loop around L (one input, one output).
StabilityMargins margins(const StateSpace& L, const MarginOptions& options = {});

}  // namespace ambstudio::lti
