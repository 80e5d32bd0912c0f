#pragma once
// SLICOT's AB13MD (Debian libslicot-dev) as an independent oracle: the Fan–Tits–Doyle upper bound of mixed μ
// for structures of non-repeated real scalars and square full complex blocks (the only ones it takes).
#include <Eigen/Dense>
#include <algorithm>
#include <complex>
#include <vector>

#include "mu/block_structure.hpp"

extern "C" void ab13md_(const char* fact, const int* n, std::complex<double>* z, const int* ldz, const int* m,
                        const int* nblock, const int* itype, double* x, double* bound, double* d, double* g, int* iwork,
                        double* dwork, const int* ldwork, std::complex<double>* zwork, const int* lzwork, int* info,
                        int fact_length);

namespace ambstudio::testing {

/// AB13MD's bound for M; info receives its INFO (0 on success). Real blocks must be r1, full blocks square.
inline double ab13md_bound(const Eigen::MatrixXcd& M, const mu::BlockStructure& s, int& info) {
  const int n = int(M.rows()), m = s.size();
  std::vector<int> sizes, types;
  for (const auto& b : s.blocks()) sizes.push_back(b.outputs), types.push_back(b.is_real() ? 1 : 2);
  Eigen::MatrixXcd z = M;  // column-major, as Fortran wants; AB13MD overwrites it
  std::vector<double> x(2 * m), d(n), g(n);
  const int ldwork = 2 * n * n * n + 9 * n * n + 44 * n - 11, lzwork = 6 * n * n * n + 12 * n * n + 12 * n - 3;
  std::vector<int> iwork(std::max(4 * m - 2, n));
  std::vector<double> dwork(ldwork);
  std::vector<std::complex<double>> zwork(lzwork);
  double bound = 0;
  ab13md_("N", &n, z.data(), &n, &m, sizes.data(), types.data(), x.data(), &bound, d.data(), g.data(), iwork.data(),
          dwork.data(), &ldwork, zwork.data(), &lzwork, &info, 1);
  return bound;
}

}  // namespace ambstudio::testing
