#pragma once
// Classical gain and phase margins of a SISO open loop L, with MATLAB's conventions for margin and
// allmargin (for comparison with μ, reference appendix C, figure C.4).
//
// Conventions (MATLAB Control System Toolbox, documented for margin/allmargin):
//  - a phase crossover is a frequency where ∠L = −180° (mod 360°), i.e. L is real and negative; its gain
//    margin is k = −1/L (> 0): the loop gain factor that puts a closed-loop pole on the stability boundary
//    there. k > 1 is a gain increase, k < 1 a decrease (loops that are unstable for small gains).
//  - a gain crossover is a frequency where |L| = 1; its phase margin is 180° + ∠L wrapped to (−180°, 180°].
//  - margin's single pair: the gain margin closest to instability, i.e. the smallest |log k| ("closest to
//    0 dB"), and the phase margin with the smallest |PM| ("closest to 0°"); ties go to the lower
//    frequency. +inf (frequency NaN) when there is no crossover of that kind.
//  - ω = 0 counts as a phase crossover when L(0) is finite and negative (as MATLAB reports); so does the
//    Nyquist frequency of a discrete loop when L(−1) < 0 (a closed-loop pole then reaches z = −1 at that
//    gain). Nothing else is reported at Nyquist.
//
// Method (exact crossings, no frequency grid, so a crossover band of any width is found):
//  - gain crossovers: the imaginary eigenvalues of the Hamiltonian of L at level 1 (level_crossings in
//    norms.hpp), then Newton steps on log|L(jω)|;
//  - phase crossovers: the imaginary-axis zeros of F(s) = L(s) − L(−s) = 2j·Im L(jω) (a 2n-state system,
//    zeros by the QZ pencil of transmission_zeros), then Newton steps on Im L/|L|;
//  - discrete loops are mapped to continuous time by the bilinear transform z = (1 + s)/(1 − s), which
//    keeps the values of L on the unit circle (e^{jθ} ↔ s = j·tan(θ/2)); crossings map back exactly.
//    A discrete loop with a pole at z = −1 is rejected (NumericalFailure from d2c).
#include <string>
#include <vector>

#include "lti/state_space.hpp"

namespace ambstudio::lti {

struct GainMarginCrossing {
  double gain_margin = 0;   ///< k = −1/L(jω) at a phase crossover
  double frequency_hz = 0;  ///< the phase crossover
};

struct PhaseMarginCrossing {
  double phase_margin_deg = 0;  ///< 180° + ∠L at a gain crossover, in (−180°, 180°]
  double frequency_hz = 0;      ///< the gain crossover
};

/// Every crossover (MATLAB's allmargin, without delay margins), sorted by frequency.
struct AllMargins {
  std::vector<GainMarginCrossing> gain_margins;
  std::vector<PhaseMarginCrossing> phase_margins;
  bool closed_loop_stable = false;  ///< poles of L/(1 + L) inside the stability region
  std::string method;               ///< how the crossings were found
};

/// MATLAB's margin: one gain margin and one phase margin chosen as in the conventions above.
struct StabilityMargins {
  double gain_margin = 0;         ///< smallest |log k| over the phase crossovers; +inf if none
  double phase_crossover_hz = 0;  ///< where that phase crossover is (NaN if none)
  double phase_margin_deg = 0;    ///< smallest |PM| over the gain crossovers; +inf if none
  double gain_crossover_hz = 0;   ///< where that gain crossover is (NaN if none)
  bool closed_loop_stable = false;
};

/// All crossovers of the negative-feedback loop around L (one input, one output).
/// Throws NumericalFailure if |L(∞)| = 1 (continuous) or |L(−1)| = 1 (discrete) — then |L| = 1 is not
/// confined to isolated frequencies by the level-set test — or for a discrete pole at z = −1.
AllMargins all_margins(const StateSpace& L);

/// Margins of the negative-feedback loop around L (one input, one output), MATLAB's margin choice.
StabilityMargins margins(const StateSpace& L);

}  // namespace ambstudio::lti
