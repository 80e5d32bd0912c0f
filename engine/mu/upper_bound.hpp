#pragma once
// The D–G upper bound of the mixed structured singular value (reference section 4.1; Fan, Tits & Doyle
// 1991; Young, Newlin & Doyle 1995): μ_Δ(M) ≤ β whenever some D > 0 that commutes with Δ and some
// Hermitian G, zero outside the real blocks, satisfy
//     M* D M + j (G M − M* G) − β² D ≤ 0.
// With D = L L* this is β² ≥ λ_max(N* N + j (G̃ N − N* G̃)), N = L* M L^{-*}, G̃ = L⁻¹ G L^{-*}; the bound is
// minimised over (L, G̃) by BFGS. Every iterate is a valid bound, so an early stop is conservative, never
// optimistic. Without real blocks (or with use_g_scalings off) it is the classical σ̄(D^{1/2} M D^{-1/2}).
#include <Eigen/Dense>
#include <vector>

#include "mu/block_structure.hpp"

namespace ambstudio::mu {

struct UpperBoundOptions {
  int max_iterations = 200;        ///< BFGS iterations
  double relative_tolerance = 1e-12;  ///< stop when an iteration lowers β² by less than this (relative)
  bool use_g_scalings = true;      ///< G on the real blocks (off: the complex bound, which ignores realness)
};

struct UpperBound {
  double value = 0;             ///< β: μ_Δ(M) ≤ β
  Eigen::MatrixXcd D, G;        ///< the scalings that certify it, on the padded square structure
  std::vector<double> scaling_parameters;  ///< (L, G̃) as optimised: pass to warm-start a nearby point
  int iterations = 0;
  bool converged = false;       ///< the tolerance was met before max_iterations
};

/// M has delta_inputs() rows and delta_outputs() columns. warm_start: scaling_parameters of an earlier
/// result for the same structure (e.g. the previous frequency), or empty.
UpperBound mu_upper_bound(const Eigen::MatrixXcd& M, const BlockStructure& structure,
                          const UpperBoundOptions& options = {}, const std::vector<double>& warm_start = {});

}  // namespace ambstudio::mu
