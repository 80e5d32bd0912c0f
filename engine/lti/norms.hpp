#pragma once
// System norms: H∞ (peak gain) by the Hamiltonian level-set method of Bruinsma & Steinbuch (1990),
// H2 from the controllability Gramian.
#include <string>
#include <vector>

#include "lti/state_space.hpp"

namespace ambstudio::lti {

struct PeakGainOptions {
  /// Relative accuracy of the returned value: the true peak lies in [value, value·(1 + 2·tolerance)]
  /// (up to rounding in the Hamiltonian eigenvalues and in evaluating G: for a sharp peak of non-normal data the
  /// double-precision σ_max(G(jω)) itself can be off by ~1e-9 relative; engine/lti/README.md, hinf17). 1e-10 costs about the same as 1e-9: the level-set
  /// iteration converges quadratically and usually stops after one or two eigenvalue problems.
  double relative_tolerance = 1e-9;
  /// Bound on level-set iterations (each is one 2n×2n Hamiltonian eigenvalue problem). The iteration
  /// raises its lower bound by at least the factor 1 + 2·tolerance per step, so it always ends; this limit
  /// only turns pathological cases into a NumericalFailure.
  int max_iterations = 60;
};

struct PeakGain {
  double value = 0;              ///< max over frequency of σ_max(G), +inf for poles on the stability boundary
  double peak_frequency_hz = 0;  ///< where it is attained (inf: at infinite frequency, i.e. σ_max(D))
  int iterations = 0;            ///< Hamiltonian eigenvalue problems solved
  double upper_bound = 0;        ///< last level proven to have no crossing (value ≤ peak ≤ upper_bound)
  std::string method;            ///< how it was obtained, including why the iteration stopped
};

/// L∞ norm: the peak of σ_max(G) over all frequencies, for any system (stable or not).
///
/// Continuous systems (Bruinsma & Steinbuch 1990; Boyd & Balakrishnan 1990):
///  1. lower bound: σ_max at ω = 0, ω = ∞ (σ_max(D)) and every pole's natural frequency |p|, then a local
///     maximization of σ_max(G(jω)) from the best of these (this alone usually finds the peak, which is
///     what makes lightly damped modes cheap);
///  2. level γ = (1 + 2·tolerance)·bound: the purely imaginary eigenvalues jω of the Hamiltonian H(γ) are
///     the frequencies where some singular value of G(jω) equals γ. Candidates pass a scaled test
///     |Re λ| ≤ 1e-6·|λ| and are confirmed by evaluating G at ω (some σ_i within 1e-5·γ of γ);
///  3. no confirmed crossing: the peak is below γ, done. Otherwise σ_max is probed at the midpoints of
///     consecutive crossings (and maximized locally from the best); if no probe reaches γ, σ_max < γ on
///     every interval, so the peak is below γ as well, done; else the bound rises and step 2 repeats.
/// Discrete systems are mapped to continuous time by the bilinear transform z = (1 + s)/(1 − s), which maps
/// the unit circle onto the imaginary axis (e^{jθ} ↔ s = j·tan(θ/2)) and preserves the frequency-response
/// values; ω = ∞ of the image is the Nyquist frequency. (Not the symplectic pencil: one code path.)
PeakGain peak_gain(const StateSpace& sys, const PeakGainOptions& options = {});

/// H∞ norm: the peak gain of a stable system; +inf (with the reason in `method`) for an unstable one.
PeakGain hinf_norm(const StateSpace& sys, const PeakGainOptions& options = {});

/// Frequencies ω ≥ 0 (rad/s, sorted) where some singular value of the continuous system's G(jω) equals
/// `level`: the imaginary eigenvalues of the Hamiltonian H(level), each confirmed by evaluating G (the step
/// 2 of peak_gain). Needs a continuous system and level > σ_max(D) or level < σ_min(D) (level not a singular
/// value of D). Used by margins for the gain crossovers |L(jω)| = 1.
std::vector<double> level_crossings(const StateSpace& continuous_sys, double level);

/// H2 norm: sqrt(trace(C P Cᵀ)) with A P + P Aᵀ + B Bᵀ = 0 (continuous; +inf if D ≠ 0 or unstable),
/// or sqrt(trace(C P Cᵀ + D Dᵀ)) with A P Aᵀ − P + B Bᵀ = 0 (discrete; +inf if unstable).
double h2_norm(const StateSpace& sys);

}  // namespace ambstudio::lti
