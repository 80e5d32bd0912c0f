#include "ident/modal_form.hpp"

#include <complex>

namespace ambstudio::ident {

std::optional<ModalForm> modal_form(const Eigen::MatrixXd& A) {
  using Eigen::Index;
  const Index n = A.rows();
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  if (es.info() != Eigen::Success) return std::nullopt;
  ModalForm f;
  f.V.resize(n, n);
  Index col = 0;
  for (Index k = 0; k < n && col < n; ++k) {
    const std::complex<double> lambda = es.eigenvalues()(k);
    if (lambda.imag() < 0) continue;  // the conjugate of a pair already taken
    const Eigen::VectorXcd v = es.eigenvectors().col(k);
    const bool pair = lambda.imag() > 0;
    if (col + (pair ? 2 : 1) > n) return std::nullopt;
    f.start.push_back(col), f.size.push_back(pair ? 2 : 1), f.a.push_back(lambda.real()), f.b.push_back(lambda.imag());
    f.V.col(col++) = v.real();
    if (pair) f.V.col(col++) = v.imag();
  }
  if (col != n) return std::nullopt;
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(f.V).singularValues();
  if (!(sv(n - 1) > 1e-6 * sv(0))) return std::nullopt;
  return f;
}

}  // namespace ambstudio::ident
