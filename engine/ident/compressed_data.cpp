#include "ident/compressed_data.hpp"

#include <algorithm>
#include <string>

#include "core/errors.hpp"
#include "ident/blas_kernels.hpp"

namespace ambstudio::ident {

CompressedData::CompressedData(Eigen::Index columns) : columns_(columns), R_(0, columns) {}

void CompressedData::add_rows(const Eigen::Ref<const Eigen::MatrixXd>& rows) {
  if (rows.rows() == 0) return;
  const Eigen::Index previous = R_.rows();
  stack_.resize(previous + rows.rows(), columns_);
  stack_.topRows(previous) = R_;
  stack_.bottomRows(rows.rows()) = rows;
  householder_qr_in_place(stack_, reflectors_, work_);
  const Eigen::Index kept = std::min(stack_.rows(), columns_);
  R_ = stack_.topRows(kept).triangularView<Eigen::Upper>();
  rows_seen_ += rows.rows();
}

Eigen::MatrixXd solve_least_squares(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const char* what) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  qr.setThreshold(1e-12);
  if (X.cols() > 0 && qr.rank() < X.cols())
    throw NumericalFailure(std::string(what) + ": the regression is singular (rank " + std::to_string(qr.rank()) +
                           " of " + std::to_string(X.cols()) + " regressors)");
  return qr.solve(Y);
}

}  // namespace ambstudio::ident
