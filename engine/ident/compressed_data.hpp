#pragma once
// CompressedData: the triangular factor R of a tall data matrix M (samples × columns) accumulated in row
// blocks — stack the previous R on the next block and re-factor (Householder QR, LAPACK's dgeqrt) — so that
// MᵀM = RᵀR without ever holding M. Memory is O(columns²), whatever the number of samples.
//
// Every least-squares problem on linear combinations of M's columns is the same problem on R's rows:
// min ‖M T_r θ − M T_t‖ = min ‖R T_r θ − R T_t‖ (M = Q R, Q orthonormal columns). Subspace identification
// (the LQ factor of the block Hankel matrix, L = Rᵀ), ARX, the PEM Gauss–Newton step and the initial-state
// estimate all solve their regressions this way, in the numerically stable QR form (no normal equations).
#include <Eigen/Dense>
#include <vector>

namespace ambstudio::ident {

class CompressedData {
 public:
  explicit CompressedData(Eigen::Index columns);
  /// Appends rows (any number, same column count) and re-factors.
  void add_rows(const Eigen::Ref<const Eigen::MatrixXd>& rows);
  /// Upper-triangular factor, min(rows seen, columns) × columns.
  const Eigen::MatrixXd& R() const { return R_; }
  Eigen::Index rows_seen() const { return rows_seen_; }
  Eigen::Index columns() const { return columns_; }

 private:
  Eigen::Index columns_;
  Eigen::Index rows_seen_ = 0;
  Eigen::MatrixXd R_;
  Eigen::MatrixXd stack_;
  std::vector<double> reflectors_, work_;  // dgeqrt's block reflector factors and workspace, reused
};

/// Least-squares solution of min ‖X θ − Y‖ (θ: X.cols() × Y.cols()) by column-pivoting QR; throws
/// NumericalFailure naming `what` when X is rank-deficient (relative pivot below 1e-12).
Eigen::MatrixXd solve_least_squares(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const char* what);

}  // namespace ambstudio::ident
