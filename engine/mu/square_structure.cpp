#include "mu/square_structure.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace ambstudio::mu::detail {

SquareStructure::SquareStructure(const BlockStructure& structure) : original(structure) {
  for (int k = 0; k < structure.size(); ++k) {
    const auto& b = structure.blocks()[k];
    const int K = std::max(b.outputs, b.inputs);
    blocks.push_back({b.kind, K, n});
    for (int i = 0; i < K; ++i) {
      z_of.push_back(i < b.inputs ? structure.input_offset(k) + i : -1);
      w_of.push_back(i < b.outputs ? structure.output_offset(k) + i : -1);
    }
    n += K;
  }
}

Eigen::MatrixXcd SquareStructure::pad(const Eigen::MatrixXcd& M) const {
  Eigen::MatrixXcd S = Eigen::MatrixXcd::Zero(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if (z_of[r] >= 0 && w_of[c] >= 0) S(r, c) = M(z_of[r], w_of[c]);
  return S;
}

Eigen::MatrixXcd SquareStructure::unpad(const Eigen::MatrixXcd& square_delta) const {
  Eigen::MatrixXcd Delta = Eigen::MatrixXcd::Zero(original.delta_outputs(), original.delta_inputs());
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if (w_of[r] >= 0 && z_of[c] >= 0) Delta(w_of[r], z_of[c]) = square_delta(r, c);
  return Delta;
}

double SquareStructure::block_norm(const Eigen::MatrixXcd& square_delta) const {
  double largest = 0;
  for (const auto& b : blocks) {
    const Eigen::MatrixXcd block = square_delta.block(b.offset, b.offset, b.size, b.size);
    largest = std::max(largest, Eigen::JacobiSVD<Eigen::MatrixXcd>(block).singularValues()(0));
  }
  return largest;
}

std::complex<double> top_eigenvalue(const Eigen::MatrixXcd& A) {
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(A, false);
  std::complex<double> top(0, 0);
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    if (std::abs(eig.eigenvalues()(i)) > std::abs(top)) top = eig.eigenvalues()(i);
  return top;
}

Eigen::VectorXcd left_eigenvector(const Eigen::MatrixXcd& V, Eigen::Index k) {
  Eigen::VectorXcd e = Eigen::VectorXcd::Zero(V.rows());
  e(k) = 1.0;
  return Eigen::PartialPivLU<Eigen::MatrixXcd>(V.transpose()).solve(e).conjugate();
}

}  // namespace ambstudio::mu::detail
