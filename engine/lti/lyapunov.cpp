#include "lti/lyapunov.hpp"

#include <limits>

#include "core/errors.hpp"

namespace ambstudio::lti {
namespace {

using Eigen::MatrixXcd;

struct Schur {
  MatrixXcd T, U;
};

Schur complex_schur(const Eigen::MatrixXd& A) {
  Eigen::ComplexSchur<MatrixXcd> cs(A.cast<std::complex<double>>());
  if (cs.info() != Eigen::Success) throw NumericalFailure("Lyapunov: Schur decomposition did not converge");
  return {cs.matrixT(), cs.matrixU()};
}

void check_conditioning(const MatrixXcd& M, const char* what) {
  const double d = M.diagonal().cwiseAbs().minCoeff();
  if (d < 1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, M.cwiseAbs().maxCoeff()))
    throw NumericalFailure(std::string(what) + ": equation is singular (eigenvalues on the stability boundary)");
}

}  // namespace

Eigen::MatrixXd solve_continuous_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  if (n == 0) return Eigen::MatrixXd(0, 0);
  const Schur s = complex_schur(A);
  const MatrixXcd Qt = s.U.adjoint() * Q.cast<std::complex<double>>() * s.U;
  MatrixXcd X = MatrixXcd::Zero(n, n);
  // Column j of T X + X Tᴴ = −Q̃ couples only to columns k > j, because Tᴴ is lower triangular.
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    Eigen::VectorXcd rhs = -Qt.col(j);
    for (Eigen::Index k = j + 1; k < n; ++k) rhs -= std::conj(s.T(j, k)) * X.col(k);
    MatrixXcd M = s.T;
    M.diagonal().array() += std::conj(s.T(j, j));
    check_conditioning(M, "continuous Lyapunov");
    X.col(j) = M.triangularView<Eigen::Upper>().solve(rhs);
  }
  const Eigen::MatrixXd R = (s.U * X * s.U.adjoint()).real();
  return 0.5 * (R + R.transpose());
}

Eigen::MatrixXd solve_discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  if (n == 0) return Eigen::MatrixXd(0, 0);
  const Schur s = complex_schur(A);
  const MatrixXcd Qt = s.U.adjoint() * Q.cast<std::complex<double>>() * s.U;
  MatrixXcd X = MatrixXcd::Zero(n, n);
  // Column j of T X Tᴴ − X = −Q̃: (conj(t_jj) T − I) x_j = −q_j − T Σ_{k>j} conj(t_jk) x_k.
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    Eigen::VectorXcd acc = Eigen::VectorXcd::Zero(n);
    for (Eigen::Index k = j + 1; k < n; ++k) acc += std::conj(s.T(j, k)) * X.col(k);
    Eigen::VectorXcd rhs = -Qt.col(j) - s.T * acc;
    MatrixXcd M = std::conj(s.T(j, j)) * s.T;
    M.diagonal().array() -= 1.0;
    check_conditioning(M, "discrete Lyapunov");
    X.col(j) = M.triangularView<Eigen::Upper>().solve(rhs);
  }
  const Eigen::MatrixXd R = (s.U * X * s.U.adjoint()).real();
  return 0.5 * (R + R.transpose());
}

}  // namespace ambstudio::lti
