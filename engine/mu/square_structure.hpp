#pragma once
// Internal: a block structure made square. A full block Δ_i of M×N is padded to K×K with K = max(M, N);
// the rows and columns this adds to M are zero, which leaves μ unchanged (they meet nothing), and makes
// the D and G scalings of the bounds act on one space (Young, Newlin & Doyle's square formulation).
#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "mu/block_structure.hpp"

namespace ambstudio::mu::detail {

struct SquareBlock {
  BlockKind kind;
  int size;    ///< K: the padded side
  int offset;  ///< first row/column in the square M
};

struct SquareStructure {
  explicit SquareStructure(const BlockStructure& structure);

  /// M (delta_inputs × delta_outputs) padded to n×n.
  Eigen::MatrixXcd pad(const Eigen::MatrixXcd& M) const;
  /// A square perturbation (n×n, block diagonal) cut back to Δ's shape (delta_outputs × delta_inputs).
  Eigen::MatrixXcd unpad(const Eigen::MatrixXcd& square_delta) const;
  /// The largest σ̄ over the blocks of a block-diagonal n×n matrix (‖Δ‖ in μ's sense).
  double block_norm(const Eigen::MatrixXcd& square_delta) const;

  const BlockStructure& original;
  std::vector<SquareBlock> blocks;
  int n = 0;
  // Row (Δ input, M output) and column (Δ output, M input) of the original for each square index, −1 for a pad.
  std::vector<int> z_of, w_of;
};

/// The eigenvalue of A of largest modulus.
std::complex<double> top_eigenvalue(const Eigen::MatrixXcd& A);

/// The left eigenvector y (y* A = λ_k y*) for column k of the right eigenvector matrix V: row k of V⁻¹.
Eigen::VectorXcd left_eigenvector(const Eigen::MatrixXcd& V, Eigen::Index k);

}  // namespace ambstudio::mu::detail
