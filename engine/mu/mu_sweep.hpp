#pragma once
// μ over frequency for an LTI system M (the N11 block of the loop, reference (4.5)–(4.9)): upper and lower
// bounds on a log grid (1,000 points by default, as in the reference), refined where the grid would miss
// the peak, the peak and its stability margin 1/μ, and a check of the peak: the destabilising
// perturbation of the lower bound, closed around M, must put a pole on the stability boundary at the
// reported frequency.
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "jobs/cancellation.hpp"
#include "lti/state_space.hpp"
#include "mu/block_structure.hpp"
#include "mu/lower_bound.hpp"
#include "mu/upper_bound.hpp"

namespace ambstudio::mu {

struct MuSweepOptions {
  double fmin_hz = 1e-3;
  double fmax_hz = 1e3;  ///< clipped to the Nyquist frequency for a discrete M
  int points = 1000;     ///< log-spaced grid points (reference: 1,000)
  bool include_dc = true;  ///< also evaluate at 0 Hz (where an integrator in the loop often puts a real-μ boundary)
  /// Search between grid points: for real blocks, the frequency where an eigenvalue of M(jω)Q crosses the
  /// real axis (a real-μ spike has zero width, so a grid almost never lands on it); and golden-section
  /// refinement of the upper bound around its grid peak.
  bool refine = true;
  /// With refine: a point at the damped frequency |Im s| of each pole s of M whose damping ratio
  /// ζ = −Re s/|s| is below this, within the grid's band (a discrete M's pole z as s = log(z)/Ts), marked
  /// refined. A mode's complex-μ peak is about 2ζ wide (relative, at half power) and the grid loses up to
  /// 1 − 1/√(1 + (Δ/2ζ)²) of it between points Δ apart in ln f: with the default 0.05 at most 1 % on the
  /// default grid (Δ = 1.4 %) for the modes it leaves out; a coarser grid may want more. 0: none.
  double resonance_damping = 0.05;
  UpperBoundOptions upper;
  LowerBoundOptions lower;
  /// The full multi-start lower bound at every this many grid points, at the upper bound's grid peak and
  /// its neighbours; every point also continues the last worst perturbation found (one local search).
  /// Every point's lower bound is certified either way. 1: multi-start everywhere.
  int full_lower_bound_every = 10;
  /// Starts of those multi-starts where the point's upper bound is at most the best lower bound certified
  /// so far (the grid peak's first): μ there cannot exceed it, so the point cannot hold the peak. The
  /// default 2 (+I and −I) keeps the lower curve as tight as all of lower.starts did on the benchmark at a
  /// third of the cost; 0 leaves such points the continued local search; lower.starts searches them alike.
  int below_peak_starts = 2;
  /// The relative gap (upper − lower)/upper at the peak above which the result carries a warning.
  double gap_warning = 0.1;
  jobs::CancellationToken cancel;
  jobs::ProgressCallback progress;
};

struct MuPoint {
  double frequency_hz = 0;
  double upper = 0, lower = 0;
  bool refined = false;  ///< added by the refinement (a real-μ crossing, the peak, a resonance), not on the grid
  /// With lower.dither = ε > 0: a certified lower bound of the dithered μ (every real δ → δ + εγ, γ complex;
  /// LowerBound::dithered_value), which is at least the real μ: a bound of the dithered μ, not of the real
  /// one (upper and lower are). 0 when off.
  double dithered_lower = 0;
};

/// The lower bound's destabilising perturbation closed around M.
struct PeakVerification {
  double frequency_hz = 0;
  std::complex<double> boundary_point;  ///< j2πf (continuous) or e^{j2πfTs} (discrete)
  std::complex<double> nearest_pole;    ///< of the loop closed with Δ
  double distance = 0;                  ///< |pole − boundary point| / (1 + |boundary point|)
  bool verified = false;                ///< distance ≤ 1e-6, or the loop is not well posed
  /// false: I − DΔ is singular, so the loop closed with Δ has no solution at any frequency (M's feedthrough
  /// carries the peak, e.g. a static channel); Δ then destabilises, and verified is set.
  bool well_posed = true;
};

struct MuSweep {
  std::vector<MuPoint> points;  ///< sorted by frequency
  double peak_upper = 0, peak_upper_frequency_hz = 0;
  double peak_lower = 0, peak_lower_frequency_hz = 0;
  double margin = 0;             ///< 1/peak_upper: guaranteed stable for every Δ with ‖Δ‖ < margin
  double destabilising_size = 0;  ///< 1/peak_lower: a Δ of this size destabilises (∞ when none was found)
  Eigen::MatrixXcd worst_perturbation;  ///< that Δ
  PeakVerification verification;
  double gap_at_peak = 0;  ///< (peak_upper − peak_lower)/peak_upper
  std::vector<std::string> warnings;
  int refined_points = 0;  ///< points with refined set
  double dither = 0;  ///< lower.dither of the run (0: off)
  double peak_dithered_lower = 0, peak_dithered_lower_frequency_hz = 0;  ///< the largest MuPoint::dithered_lower
};

/// Throws InvalidInput when the structure does not fit M's channels or the grid is bad, and
/// NumericalFailure when M itself is unstable (the nominal loop must be stable for μ to mean anything).
MuSweep mu_sweep(const lti::StateSpace& M, const BlockStructure& structure, const MuSweepOptions& options = {});

/// Whether the loop of M closed with a constant Δ is well posed: |det(I − D Δ)| > 1e-14.
bool well_posed(const lti::StateSpace& M, const Eigen::MatrixXcd& Delta);

/// The poles of M closed with a constant (complex) Δ: eig(A + B Δ (I − D Δ)⁻¹ C). Throws NumericalFailure
/// if I − D Δ is singular (the loop is not well posed).
std::vector<std::complex<double>> closed_loop_poles(const lti::StateSpace& M, const Eigen::MatrixXcd& Delta);

}  // namespace ambstudio::mu
