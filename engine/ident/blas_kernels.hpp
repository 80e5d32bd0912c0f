#pragma once
// The dense kernels of the identification's inner loops, by OpenBLAS (LAPACK/BLAS, Fortran interface).
// Eigen's own kernels are compiled for baseline x86-64 (SSE2); OpenBLAS picks AVX2/AVX-512 kernels at run
// time, which made the QR compression and the PEM sensitivities 2–3 times faster (engine/ident/README.md).
// OpenBLAS runs single-threaded here: the jobs run in parallel already, and a threaded BLAS under them would
// oversubscribe the cores (and its reductions would depend on the thread count).
#include <Eigen/Dense>
#include <vector>

namespace ambstudio::ident {

/// Householder QR of `a` in place (R in its upper triangle; the reflectors below it), by LAPACK's dgeqrt.
/// `factors` and `work` are workspace, kept by the caller between calls of the same shape.
void householder_qr_in_place(Eigen::MatrixXd& a, std::vector<double>& factors, std::vector<double>& work);

/// c = a · b (dgemm); c must already have a.rows() × b.cols().
void multiply(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
              Eigen::Ref<Eigen::MatrixXd> c);

}  // namespace ambstudio::ident
