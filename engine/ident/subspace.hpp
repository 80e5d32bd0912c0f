#pragma once
// Subspace identification of MIMO discrete state-space models: N4SID (Van Overschee & De Moor 1994) and
// MOESP (Verhaegen 1994), the first step of the reference's procedure (section 3.6: "subspace methods
// regularly provide the initial estimate from which PEM algorithms proceed").
//
// Both start from the LQ factorisation of the block Hankel matrix [U_f; U_p; Y_p; Y_f] (s block rows of
// past and of future): for well-conditioned data, the Cholesky factor of its Gram matrix, which the
// block-Hankel shift structure gives from the signals' lagged products (SLICOT IB01MD's Cholesky
// algorithm); otherwise the Householder QR of its rows, accumulated in chunks of samples (CompressedData).
// Either way memory grows with the number of block rows, not with the samples. The extended observability matrix Γ_s comes from a weighted
// SVD of the oblique projection O = Y_f /_{U_f} W_p:
//   Unit (N4SID):  O itself;   Moesp: O Π⊥_{U_f} (= L32 of the LQ factor, PO-MOESP);
//   Cva: (Y_f Π⊥ Y_fᵀ)^{-1/2} O Π⊥ (canonical variates).
// The state is a linear function of the past: x̂[k] = Γ^† O_i (s past samples) and x̂[k+1] = Γ⁻^† O_{i+1}
// (s + 1 past samples, Γ⁻ without its last block row), both as matrices applied to windows of the data.
// A and C follow from the shift invariance of Γ, B and D (and x0) from the simulation error when A is stable
// (SLICOT IB01BD's combined approach); for an unstable A (a plant under feedback) all four come from the
// state-sequence regression [x̂[k+1]; y[k]] = [A B; C D][x̂[k]; u[k]], which simulates nothing. N4SID and
// MOESP thus differ in the weighting of the SVD (MATLAB's N4Weight), which is selectable. The residuals
// of the state and output equations give the noise
// covariances and, through the Riccati equation, the innovations gain K.
// All of it runs on the signals scaled to unit spread (signal_scaling.hpp), so that the rank decisions do not
// depend on the units; the model is returned in the signals' units.
#include <Eigen/Dense>
#include <string>

#include "ident/innovations_model.hpp"
#include "jobs/cancellation.hpp"

namespace ambstudio::ident {

enum class SubspaceMethod { N4sid, Moesp };
enum class SubspaceWeighting {
  Default,  ///< Cva for N4SID (MATLAB's n4sid chooses between CVA and MOESP), Moesp for MOESP
  Unit,     ///< W1 = W2 = I (the oblique projection, N4SID)
  Moesp,    ///< W2 = Π⊥ of the future inputs (MATLAB's N4Weight 'MOESP')
  Cva,      ///< W1 = (Y_f Π⊥ Y_fᵀ)^{-1/2}, W2 = Π⊥ (MATLAB's 'CVA')
};

/// How the LQ factor of the Hankel matrix was computed.
enum class HankelFactorisation {
  Cholesky,  ///< of HᵀH built from the lagged products, O(N s (m + p)²); squares the condition number
  Qr,        ///< Householder QR of H's rows, O(N s² (m + p)²)
};

struct SubspaceOptions {
  SubspaceMethod method = SubspaceMethod::N4sid;
  SubspaceWeighting weighting = SubspaceWeighting::Default;
  /// Model order; 0 = proposed from the largest gap log(σ_n/σ_{n+1}) among n = 1 … max_order.
  int order = 0;
  int max_order = 10;
  /// Block rows s of past and future; 0 = max(order + 1, 10) (or max(max_order + 1, 10) for a proposed order).
  /// The order must be less than s.
  int block_rows = 0;
  /// Estimate D; off by default (MATLAB's n4sid), and it must be off for closed-loop data whose controller
  /// has no delay, since u[k] then depends on y[k].
  bool feedthrough = false;
  /// Largest condition number κ(H) of the Hankel matrix for which its factor is taken from the Cholesky
  /// factorisation of HᵀH (relative error about u·κ² ≈ 1e-8 at the default, against u·κ for the QR); above it,
  /// or when HᵀH is singular (exact data), the QR is used. 0: always the QR.
  double cholesky_max_condition = 1e4;
  /// Samples per chunk of the QR factorisation (bounds the working memory: chunk × 2s(m + p) doubles).
  Eigen::Index chunk_rows = 4096;
  jobs::ProgressCallback progress;
  jobs::CancellationToken cancel;
};

struct SubspaceResult {
  InnovationsModel model;
  /// Of the weighted projection of the signals scaled to unit spread, all of them (for the order choice).
  Eigen::VectorXd singular_values;
  int order = 0;
  bool order_proposed = false;      ///< chosen from the singular-value gap
  int block_rows = 0;
  SubspaceMethod method = SubspaceMethod::N4sid;
  SubspaceWeighting weighting = SubspaceWeighting::Unit;  ///< the one used (Default resolved)
  HankelFactorisation hankel_factorisation = HankelFactorisation::Qr;  ///< the one used
  double hankel_condition = 0;      ///< κ(H) of the scaled signals' Hankel matrix; 0 when the QR was requested
  std::string description;          ///< how it was obtained, for the model's provenance
};

/// u: samples × inputs, y: samples × outputs, Ts the sampling period [s]. Throws InvalidInput for data that
/// cannot identify the requested model (NaN, constant or not persistently exciting inputs, too few samples
/// for the Hankel matrix, order ≥ block rows) and NumericalFailure for a singular regression.
SubspaceResult subspace_identify(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, double Ts,
                                 const SubspaceOptions& options = {});

/// The order with the largest gap log(σ_n/σ_{n+1}), n = 1 … min(max_order, σ.size() − 1); σ below
/// 1e-12 σ₁ count as 1e-12 σ₁ (rounding noise of exact data).
int order_from_singular_values(const Eigen::VectorXd& singular_values, int max_order);

const char* to_string(SubspaceMethod m);
const char* to_string(SubspaceWeighting w);
const char* to_string(HankelFactorisation f);

}  // namespace ambstudio::ident
