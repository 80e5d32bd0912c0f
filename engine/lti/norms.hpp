#pragma once
// System norms: H∞ (peak gain) by the Hamiltonian level-set method of Bruinsma & Steinbuch (1990),
// H2 from the controllability Gramian.
#include <string>

#include "lti/state_space.hpp"

namespace ambstudio::lti {

struct PeakGainOptions {
  /// Relative accuracy of the returned value: the true peak lies in [value, value·(1 + 2·tolerance)].
  double relative_tolerance = 1e-9;
  /// Bound on level-set iterations (each is one 2n×2n Hamiltonian eigenvalue problem).
  int max_iterations = 60;
};

struct PeakGain {
  double value = 0;              ///< max over frequency of σ_max(G), +inf for poles on the stability boundary
  double peak_frequency_hz = 0;  ///< where it is attained (inf: at infinite frequency, i.e. σ_max(D))
  int iterations = 0;            ///< Hamiltonian eigenvalue problems solved
  double upper_bound = 0;        ///< last level proven to have no crossing (value ≤ peak ≤ upper_bound)
  std::string method;            ///< how it was obtained
};

/// L∞ norm: the peak of σ_max(G) over all frequencies, for any system (stable or not).
/// Discrete systems are mapped by z = (1 + s)/(1 − s), which preserves the frequency-response values.
PeakGain peak_gain(const StateSpace& sys, const PeakGainOptions& options = {});

/// H∞ norm: the peak gain of a stable system; +inf (with the reason in `method`) for an unstable one.
PeakGain hinf_norm(const StateSpace& sys, const PeakGainOptions& options = {});

/// H2 norm: sqrt(trace(C P Cᵀ)) with A P + P Aᵀ + B Bᵀ = 0 (continuous; +inf if D ≠ 0 or unstable),
/// or sqrt(trace(C P Cᵀ + D Dᵀ)) with A P Aᵀ − P + B Bᵀ = 0 (discrete; +inf if unstable).
double h2_norm(const StateSpace& sys);

}  // namespace ambstudio::lti
