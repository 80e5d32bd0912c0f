#pragma once
// Continuous ↔ discrete conversions (reference section 3.7.1, appendices A and B).
#include "lti/state_space.hpp"

namespace ambstudio::lti {

enum class Discretization {
  ZeroOrderHold,  ///< exact for piecewise-constant inputs: [Ad Bd; 0 I] = exp([A B; 0 0]·Ts)
  Tustin,         ///< bilinear s = c (z − 1)/(z + 1), c = 2/Ts, or c = ω/tan(ωTs/2) with prewarp, (3.23)
};

struct ConversionOptions {
  Discretization method = Discretization::ZeroOrderHold;
  /// Tustin only: the frequency (Hz) at which the continuous and discrete responses are made to agree
  /// exactly. 0 = no prewarping.
  double prewarp_hz = 0.0;
};

/// Continuous → discrete with sampling period Ts (seconds).
StateSpace c2d(const StateSpace& sys, double Ts, const ConversionOptions& options = {});

/// Discrete → continuous. ZeroOrderHold inverts exactly with the principal matrix logarithm, which
/// exists as a real matrix only if no pole lies on the closed negative real axis (clear error otherwise);
/// Tustin inverts the bilinear map (error if a pole is at z = −1).
StateSpace d2c(const StateSpace& sys, const ConversionOptions& options = {});

}  // namespace ambstudio::lti
