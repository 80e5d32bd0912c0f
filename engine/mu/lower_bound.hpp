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
  /// Complex dithering of the real blocks (reference section 5.2.1, appendix C): ε > 0 also searches the
  /// structure in which every real δ becomes δ + εγ, γ complex with |γ| ≤ 1 (the reference's 5 % is 0.05),
  /// where the search for complex blocks converges; its result is reported apart (LowerBound::dithered_*)
  /// and its perturbation seeds the real search. 0 (default): off.
  double dither = 0;
  /// Starts of the dithered search (0: as many as `starts`).
  int dither_starts = 0;
};

struct LowerBound {
  double value = 0;                 ///< μ_Δ(M) ≥ value (0: none certified)
  Eigen::MatrixXcd perturbation;    ///< Δ (delta_outputs × delta_inputs), σ̄-norm 1/value, det(I − M Δ) ≈ 0
  double singularity_residual = 0;  ///< σ_min(I − M Δ) of the certified Δ (0 in exact arithmetic)
  Eigen::MatrixXcd direction;       ///< the unit-norm Q of the best candidate (square, for mu_sweep's search)
  /// With dither ε > 0: a certified lower bound of μ of the dithered structure (dithered_problem), which
  /// is at least the real μ: it bounds the dithered μ, not the real one, and can exceed the real μ
  /// (by O(ε) near a peak, anywhere the real μ is 0 between spikes). At least `value` (a real Δ is a
  /// dithered one with γ = 0). 0: off or none certified.
  double dithered_value = 0;
  /// Its perturbation folded onto M's channels (real blocks δ + εγ, complex), det(I − M Δ) = 0.
  Eigen::MatrixXcd dithered_perturbation;
  /// Its unit-norm Q on the dithered structure's square (to continue it at a neighbouring frequency).
  Eigen::MatrixXcd dithered_direction;
};

/// Section 5.2.1's complex dithering as a μ problem of its own: the structure with a cK block of weight ε
/// appended for every real block rK, and M_aug = [I; εP] M [I, E] (P picks the real blocks' inputs of Δ, E
/// adds the new blocks' outputs to theirs), so that det(I − M_aug Δ_aug) = det(I − M (Δ + ε E Γ P)).
struct DitheredProblem {
  Eigen::MatrixXcd M;         ///< M_aug = U M V
  BlockStructure structure;   ///< the original blocks, then one cK per real block rK
  Eigen::MatrixXd U, V;       ///< [I; εP] and [I, E]
  /// Δ_aug (structure's shape) folded onto the original channels: V Δ_aug U = Δ + ε E Γ P.
  Eigen::MatrixXcd fold(const Eigen::MatrixXcd& augmented_delta) const { return V * augmented_delta * U; }
};

/// Throws InvalidInput unless 0 < epsilon ≤ 1 and the structure has a real block.
DitheredProblem dithered_problem(const Eigen::MatrixXcd& M, const BlockStructure& structure, double epsilon);

/// M has delta_inputs() rows and delta_outputs() columns.
LowerBound mu_lower_bound(const Eigen::MatrixXcd& M, const BlockStructure& structure,
                          const LowerBoundOptions& options = {});

/// One local search from a given unit-norm Q (square structure), e.g. the worst direction at a neighbouring
/// frequency: much cheaper than mu_lower_bound's multi-start, and as certified.
/// Q may be empty (no real search). With options.dither > 0, dithered_from (a dithered_direction of the
/// neighbour; may be empty) continues the dithered search too.
LowerBound mu_lower_bound_from(const Eigen::MatrixXcd& M, const BlockStructure& structure, const Eigen::MatrixXcd& Q,
                               const LowerBoundOptions& options = {}, const Eigen::MatrixXcd& dithered_from = {});

/// The bound certified by one unit-norm direction Q (square structure) at M, or value 0 if M Q has no
/// admissible eigenvalue. Used by mu_sweep to re-evaluate a direction at a nearby frequency.
LowerBound certify_direction(const Eigen::MatrixXcd& M, const BlockStructure& structure, const Eigen::MatrixXcd& Q,
                             double real_tolerance = 1e-9);

}  // namespace ambstudio::mu
