#include "ident/blas_kernels.hpp"

#include <algorithm>
#include <mutex>
#include <string>

#include "core/errors.hpp"

// LAPACK, BLAS and OpenBLAS (Fortran interface, 32-bit integers).
extern "C" {
void dgeqrt_(const int* m, const int* n, const int* nb, double* a, const int* lda, double* t, const int* ldt,
             double* work, int* info);
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc);
void openblas_set_num_threads(int threads);
}

namespace ambstudio::ident {
namespace {

void single_threaded() {
  static std::once_flag once;
  std::call_once(once, [] { openblas_set_num_threads(1); });
}

int lapack_int(Eigen::Index v) { return static_cast<int>(std::max<Eigen::Index>(1, v)); }

}  // namespace

// dgeqrt: blocks of 16 columns, each factored recursively (dgeqrt3) and applied as one block reflector, all
// of it level-3 BLAS. dgeqrf would factor these matrices, narrower than its 128-column crossover, by the
// unblocked level-2 code; 16 columns per block measured fastest of 4 … 128.
void householder_qr_in_place(Eigen::MatrixXd& a, std::vector<double>& factors, std::vector<double>& work) {
  single_threaded();
  const int m = static_cast<int>(a.rows()), n = static_cast<int>(a.cols()), k = std::min(m, n);
  const int nb = std::max(1, std::min(k, 16)), lda = lapack_int(m);
  factors.resize(static_cast<std::size_t>(nb) * static_cast<std::size_t>(std::max(1, k)));
  work.resize(static_cast<std::size_t>(nb) * static_cast<std::size_t>(std::max(1, n)));
  int info = 0;
  dgeqrt_(&m, &n, &nb, a.data(), &lda, factors.data(), &nb, work.data(), &info);
  if (info != 0) throw NumericalFailure("LAPACK dgeqrt failed (info " + std::to_string(info) + ")");
}

void multiply(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
              Eigen::Ref<Eigen::MatrixXd> c) {
  require(a.cols() == b.rows() && c.rows() == a.rows() && c.cols() == b.cols(), "multiply",
          "the factors' and the product's shapes do not match");
  if (c.size() == 0) return;
  if (a.cols() == 0) {
    c.setZero();
    return;
  }
  single_threaded();
  const int m = static_cast<int>(a.rows()), n = static_cast<int>(b.cols()), k = static_cast<int>(a.cols());
  const int lda = lapack_int(a.outerStride()), ldb = lapack_int(b.outerStride()), ldc = lapack_int(c.outerStride());
  const double one = 1, zero = 0;
  dgemm_("N", "N", &m, &n, &k, &one, a.data(), &lda, b.data(), &ldb, &zero, c.data(), &ldc);
}

}  // namespace ambstudio::ident
