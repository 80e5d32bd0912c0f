#include "ident/innovations_model.hpp"

#include <algorithm>

#include "core/errors.hpp"

namespace ambstudio::ident {

lti::StateSpace InnovationsModel::predictor() const {
  const lti::StateSpace& g = plant;
  const Eigen::Index n = g.num_states(), m = g.num_inputs(), p = g.num_outputs();
  Eigen::MatrixXd B(n, m + p), D(p, m + p);
  B << g.B() - K * g.D(), K;
  D << g.D(), Eigen::MatrixXd::Zero(p, p);
  return lti::StateSpace(g.A() - K * g.C(), B, g.C(), D, g.Ts());
}

double spectral_radius(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 0.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

Eigen::MatrixXd kalman_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                            const Eigen::MatrixXd& R, const Eigen::MatrixXd& S) {
  const Eigen::Index n = A.rows();
  const Eigen::LDLT<Eigen::MatrixXd> Rf(R);
  if (Rf.info() != Eigen::Success || !(Rf.vectorD().minCoeff() > 1e-14 * std::max(1.0, Rf.vectorD().maxCoeff())))
    throw NumericalFailure("Kalman gain: the output noise covariance is singular");
  // Remove the correlation S: Ā = A − S R⁻¹ C, Q̄ = Q − S R⁻¹ Sᵀ; then P = Ā P Āᵀ − Ā P Cᵀ(C P Cᵀ + R)⁻¹ C P Āᵀ + Q̄,
  // the control-form DARE of (Āᵀ, Cᵀ), solved by doubling: A₀ = Ā, G₀ = Cᵀ R⁻¹ C, H₀ = Q̄.
  const Eigen::MatrixXd Abar = A - S * Rf.solve(C);
  Eigen::MatrixXd H = Q - S * Rf.solve(S.transpose());
  H = 0.5 * (H + H.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);  // sampling can leave Q̄ slightly indefinite
  H = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
  Eigen::MatrixXd G = C.transpose() * Rf.solve(C);
  Eigen::MatrixXd At = Abar.transpose();  // the doubling runs on the control form's A = Āᵀ
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  bool converged = false;
  for (int it = 0; it < 200 && !converged; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + G * H);
    const Eigen::MatrixXd WA = W.solve(At), WG = W.solve(G);
    const Eigen::MatrixXd Hn = H + At.transpose() * H * WA;
    G = G + At * WG * At.transpose();
    At = At * WA;
    converged = (Hn - H).norm() <= 1e-13 * std::max(1.0, Hn.norm());
    H = 0.5 * (Hn + Hn.transpose());
    if (!H.allFinite()) break;
  }
  if (!converged) throw NumericalFailure("Kalman gain: the Riccati iteration did not converge (undetectable mode?)");
  const Eigen::MatrixXd innovation = C * H * C.transpose() + R;
  return (A * H * C.transpose() + S) * innovation.ldlt().solve(Eigen::MatrixXd::Identity(C.rows(), C.rows()));
}

}  // namespace ambstudio::ident
