#include "ident/compressed_data.hpp"

#include <algorithm>
#include <mutex>
#include <string>
#include <vector>

#include "core/errors.hpp"

// LAPACK and OpenBLAS (Fortran interface, 32-bit integers).
extern "C" {
void dgeqrt_(const int* m, const int* n, const int* nb, double* a, const int* lda, double* t, const int* ldt,
             double* work, int* info);
void openblas_set_num_threads(int threads);
}

namespace ambstudio::ident {
namespace {

// Householder QR of `a` in place (R in its upper triangle), by LAPACK's dgeqrt: blocks of 16 columns, each
// factored recursively (dgeqrt3) and applied as one block reflector, all of it level-3 BLAS. Eigen's
// HouseholderQR, compiled for baseline x86-64 (SSE2), took 70 % of a 100,000-sample N4SID; OpenBLAS picks
// AVX2/AVX-512 kernels at run time. (dgeqrf would factor these matrices, narrower than its 128-column
// crossover, by the unblocked level-2 code; 16 columns per block measured fastest of 4 … 128.)
// One thread: the jobs run in parallel already, and a threaded BLAS under them would oversubscribe the cores
// (and its reductions would depend on the thread count).
void householder_qr_in_place(Eigen::MatrixXd& a, std::vector<double>& t, std::vector<double>& work) {
  static std::once_flag single_threaded;
  std::call_once(single_threaded, [] { openblas_set_num_threads(1); });
  const int m = static_cast<int>(a.rows()), n = static_cast<int>(a.cols()), k = std::min(m, n);
  const int nb = std::max(1, std::min(k, 16)), lda = std::max(1, m);
  t.resize(static_cast<std::size_t>(nb) * static_cast<std::size_t>(std::max(1, k)));
  work.resize(static_cast<std::size_t>(nb) * static_cast<std::size_t>(std::max(1, n)));
  int info = 0;
  dgeqrt_(&m, &n, &nb, a.data(), &lda, t.data(), &nb, work.data(), &info);
  if (info != 0) throw NumericalFailure("LAPACK dgeqrt failed (info " + std::to_string(info) + ")");
}

}  // namespace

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
