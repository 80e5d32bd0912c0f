#pragma once
// SUNDIALS lets a program replace the operations of an N_Vector (its ops table; clones inherit it). For the
// plant's 8 states the serial vector's generic loops cost more than the right-hand side itself: measured
// with callgrind, N_VLinearCombination_Serial took ≈ 670 instructions per call, a quarter of a simulation.
// These are the same operations with the length known at compile time, so that they unroll and vectorize.
#include <nvector/nvector_serial.h>

#include <cmath>

namespace ambstudio::amb {

template <int N>
struct FixedLengthVectorOps {
  static double* data(N_Vector v) { return NV_DATA_S(v); }

  static int linear_combination(int nvec, double* c, N_Vector* X, N_Vector z) {
    double sum[N];
    const double* x0 = data(X[0]);
    for (int i = 0; i < N; ++i) sum[i] = c[0] * x0[i];
    for (int k = 1; k < nvec; ++k) {
      const double* x = data(X[k]);
      for (int i = 0; i < N; ++i) sum[i] += c[k] * x[i];
    }
    double* out = data(z);  // may alias one of X: written only after all terms are summed
    for (int i = 0; i < N; ++i) out[i] = sum[i];
    return 0;
  }
  static void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
    const double *xd = data(x), *yd = data(y);
    double* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
  static void scale(double c, N_Vector x, N_Vector z) {
    const double* xd = data(x);
    double* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = c * xd[i];
  }
  static void constant(double c, N_Vector z) {
    double* zd = data(z);
    for (int i = 0; i < N; ++i) zd[i] = c;
  }
  static double weighted_square_sum(N_Vector x, N_Vector w) {
    const double *xd = data(x), *wd = data(w);
    double s[2] = {0, 0};  // two partial sums: no single chain of dependent additions
    for (int i = 0; i < N; ++i) s[i % 2] += (xd[i] * wd[i]) * (xd[i] * wd[i]);
    return s[0] + s[1];
  }
  // ARKODE takes this norm of the solution after every step (its "too much accuracy" check).
  static double weighted_rms_norm(N_Vector x, N_Vector w) { return std::sqrt(weighted_square_sum(x, w) * (1.0 / N)); }

  /// Installs the operations on a serial vector of length N (before it is cloned by the integrator).
  static void install(N_Vector v) {
    v->ops->nvlinearcombination = &linear_combination;
    v->ops->nvlinearsum = &linear_sum;
    v->ops->nvscale = &scale;
    v->ops->nvconst = &constant;
    v->ops->nvwsqrsumlocal = &weighted_square_sum;
    v->ops->nvwrmsnorm = &weighted_rms_norm;
  }
};

}  // namespace ambstudio::amb
