#pragma once
// Poles, transmission zeros, DC gain and stability of a StateSpace.
#include <complex>
#include <vector>

#include "lti/state_space.hpp"

namespace ambstudio::lti {

/// The same system in balanced coordinates: A → T⁻¹AT, B → T⁻¹B, C → CT with T diagonal, powers of 2 (exact in
/// floating point; LAPACK's dgebal, Parlett–Reinsch), so that A's rows and columns have comparable norms.
/// A loop mixing metres (1e-5) with gains of 1e5 A/m needs it: unbalanced, its eigenvalues near |z| = 1 and
/// its solves with I − A lose to round-off what the data hold.
StateSpace balanced_realization(const StateSpace& sys);

/// Eigenvalues of A (balanced first), sorted by real part then imaginary part (s-plane, or z-plane for discrete systems).
std::vector<std::complex<double>> poles(const StateSpace& sys);

/// Finite transmission zeros: the finite generalized eigenvalues of the Rosenbrock pencil
/// ([A B; C D], [I 0; 0 0]) (Emami-Naeini & Van Dooren). Exact QZ for square systems; a non-square system
/// is squared down twice with fixed pseudo-random projections and the common zeros are kept.
std::vector<std::complex<double>> transmission_zeros(const StateSpace& sys);

/// Steady-state gain: D − C A⁻¹ B (continuous) or D + C (I − A)⁻¹ B (discrete), solved in balanced coordinates.
/// Throws NumericalFailure when the system has a pole at s = 0 (z = 1): within 1e-10 (relative to the largest
/// pole's size for continuous systems).
Eigen::MatrixXd dc_gain(const StateSpace& sys);

/// Asymptotic stability: all poles in the open left half plane (continuous) or strictly inside the unit
/// circle (discrete). `tolerance` is a margin on Re(p) < −tolerance or |p| < 1 − tolerance.
bool is_stable(const StateSpace& sys, double tolerance = 0.0);

/// max Re(p) (continuous) or max |p| (discrete); 0 states give −inf (continuous) or 0 (discrete).
double spectral_abscissa(const StateSpace& sys);

}  // namespace ambstudio::lti
