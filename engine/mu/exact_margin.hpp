#pragma once
// The exact real-parameter stability margin for one or two real parameters (the yardstick for μ):
// the smallest ‖δ‖∞ for which M closed with Δ = diag(δ_i I) has a pole on or beyond the stability
// boundary, found without a frequency grid — the closed-loop eigenvalues are scanned along rays in δ and
// the first loss of stability is bisected. For one parameter the rays are ±1; for two, `rays` directions
// on the unit square's boundary. 1/μ_peak of a purely real structure should equal it; where it does not,
// μ is optimistic (the grid missed a spike) or conservative (the bound's gap).
#include <complex>
#include <optional>
#include <vector>

#include "lti/state_space.hpp"
#include "mu/block_structure.hpp"

namespace ambstudio::mu {

struct ExactMarginOptions {
  double max_size = 10;  ///< search ‖δ‖∞ up to this; beyond it the margin is reported as not found
  int scan_points = 400;  ///< per ray, before bisection
  int rays = 256;         ///< for two parameters
  double tolerance = 1e-10;  ///< on ‖δ‖∞, relative
};

struct ExactMargin {
  bool found = false;
  double value = 0;               ///< the smallest destabilising ‖δ‖∞ (when found)
  std::vector<double> delta;      ///< that δ
  double crossing_frequency_hz = 0;  ///< of the closed-loop pole on the boundary there
  int rays = 0;                   ///< directions searched
};

/// Throws InvalidInput unless every block is real and there are one or two of them, and NumericalFailure
/// if M is unstable at δ = 0.
ExactMargin exact_real_margin(const lti::StateSpace& M, const BlockStructure& structure,
                              const ExactMarginOptions& options = {});

/// Whether exact_real_margin takes this structure (one or two real blocks).
inline bool has_exact_margin(const BlockStructure& s) { return s.all_real() && s.size() <= 2; }

}  // namespace ambstudio::mu
