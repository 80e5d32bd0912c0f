#pragma once
// A lower bound of the mixed structured singular value with the perturbation that attains it
// (reference section 4.1): μ_Δ(M) = max over Q in the structured unit set of the largest real eigenvalue
// of M Q (Young & Doyle 1990). A local ascent on that eigenvalue — each block moved to the maximiser of the
// eigenvalue's first-order change, the power iteration's fixed-point form — gives candidates Q; a candidate
// counts only once certified: Δ = Q/λ makes I − M Δ singular with σ̄-norm 1/λ, so λ is a lower bound.
// With real blocks a certified candidate needs a real eigenvalue, which at a single frequency exists only
// where the real-μ curve is nonzero; the sweep (mu_sweep.hpp) searches between frequencies for it.
#include <Eigen/Dense>
#include <cstdint>

#include "mu/block_structure.hpp"

namespace ambstudio::mu {

struct LowerBoundOptions {
  int starts = 6;          ///< starting perturbations: +I, −I, then seeded random ones
  int iterations = 80;     ///< ascent steps per start (the power iteration, converging linearly, takes 5×)
  std::uint64_t seed = 1;  ///< for the random starts
  /// A real eigenvalue is one with |Im λ| ≤ real_tolerance·|λ| (with real blocks only).
  double real_tolerance = 1e-9;
};

struct LowerBound {
  double value = 0;                 ///< μ_Δ(M) ≥ value (0: none certified)
  Eigen::MatrixXcd perturbation;    ///< Δ (delta_outputs × delta_inputs), σ̄-norm 1/value, det(I − M Δ) ≈ 0
  double singularity_residual = 0;  ///< σ_min(I − M Δ) of the certified Δ (0 in exact arithmetic)
  Eigen::MatrixXcd direction;       ///< the unit-norm Q of the best candidate (square, for mu_sweep's search)
};

/// M has delta_inputs() rows and delta_outputs() columns.
LowerBound mu_lower_bound(const Eigen::MatrixXcd& M, const BlockStructure& structure,
                          const LowerBoundOptions& options = {});

/// One local search from a given unit-norm Q (square structure), e.g. the worst direction at a neighbouring
/// frequency: much cheaper than mu_lower_bound's multi-start, and as certified.
LowerBound mu_lower_bound_from(const Eigen::MatrixXcd& M, const BlockStructure& structure, const Eigen::MatrixXcd& Q,
                               const LowerBoundOptions& options = {});

/// The bound certified by one unit-norm direction Q (square structure) at M, or value 0 if M Q has no
/// admissible eigenvalue. Used by mu_sweep to re-evaluate a direction at a nearby frequency.
LowerBound certify_direction(const Eigen::MatrixXcd& M, const BlockStructure& structure, const Eigen::MatrixXcd& Q,
                             double real_tolerance = 1e-9);

}  // namespace ambstudio::mu
