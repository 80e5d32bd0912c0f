#pragma once
// The innovations form every estimator of this module returns (Ljung, System Identification, (4.84)):
//   x[k+1] = A x[k] + B u[k] + K e[k],   y[k] = C x[k] + D u[k] + e[k],   cov e = Λ
// The plant is (A, B, C, D); K and Λ are the noise model. K = 0 is an output-error model (simulation focus).
// Its one-step predictor x̂[k+1] = (A − K C) x̂ + (B − K D) u + K y is stable whenever the model is a Kalman
// predictor, even for an unstable plant — which is what lets prediction focus identify unstable plants.
#include <Eigen/Dense>

#include "lti/state_space.hpp"

namespace ambstudio::ident {

struct InnovationsModel {
  lti::StateSpace plant;             ///< A, B, C, D (discrete, with Ts)
  Eigen::MatrixXd K;                 ///< states × outputs innovations gain
  Eigen::MatrixXd noise_covariance;  ///< Λ, outputs × outputs

  /// The one-step predictor as a system with inputs [u; y] and output ŷ[k|k−1]:
  /// (A − KC, [B − KD, K], C, [D, 0]).
  lti::StateSpace predictor() const;
};

/// Steady-state Kalman gain K = (A P Cᵀ + S)(C P Cᵀ + R)⁻¹ of x[k+1] = A x + w, y = C x + v with
/// cov [w; v] = [Q S; Sᵀ R], P the stabilising solution of the filter Riccati equation, found by the
/// structure-preserving doubling algorithm (Chu, Fan, Lin 2005), which converges quadratically and needs
/// no Schur form. Throws NumericalFailure if R is singular or the iteration does not converge (e.g. an
/// undetectable unstable mode).
Eigen::MatrixXd kalman_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                            const Eigen::MatrixXd& R, const Eigen::MatrixXd& S);

/// Spectral radius max |λ(M)| (0 for an empty matrix).
double spectral_radius(const Eigen::MatrixXd& M);

}  // namespace ambstudio::ident
