#pragma once
// Lyapunov and Stein equations by the Bartels–Stewart method on the complex Schur form A = U T Uᴴ.
#include <Eigen/Dense>

namespace ambstudio::lti {

/// X with A X + X Aᵀ + Q = 0 (continuous Lyapunov). Throws NumericalFailure if λi(A) + λj(A) ≈ 0.
Eigen::MatrixXd solve_continuous_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// X with A X Aᵀ − X + Q = 0 (discrete Lyapunov / Stein). Throws NumericalFailure if λi(A)·λj(A) ≈ 1.
Eigen::MatrixXd solve_discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace ambstudio::lti
