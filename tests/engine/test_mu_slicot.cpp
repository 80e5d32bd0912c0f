// engine/mu's upper bound against SLICOT's AB13MD (an independent implementation of the same D–G bound):
// ours must never be above it, must equal it for complex structures, and our certified lower bound must
// never exceed it. Measured on this machine: with real blocks ours is up to 1.8 % lower (tighter; AB13MD
// stops early on r1,r1,r1), never higher than 1.1e-10 relative (engine/mu/README.md).
#include <gtest/gtest.h>

#include <random>

#include "mu/lower_bound.hpp"
#include "mu/upper_bound.hpp"
#include "slicot_ab13md.hpp"

namespace ambstudio::mu {
namespace {

TEST(MuAgainstAb13md, UpperBoundNeverAboveAndEqualForComplexBlocks) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n;
  for (const char* spec : {"r1,r1,c1", "r1,f2x2", "f2x2,f1x1,r1", "r1,r1,r1", "f2x2,f2x2", "r1,r1,r1,r1", "f1x1,f3x3"}) {
    const auto s = BlockStructure::parse(spec);
    for (int t = 0; t < 20; ++t) {
      Eigen::MatrixXcd M(s.delta_inputs(), s.delta_outputs());
      for (Eigen::Index r = 0; r < M.rows(); ++r)
        for (Eigen::Index c = 0; c < M.cols(); ++c) M(r, c) = {n(rng), n(rng)};
      int info = 0;
      const double oracle = testing::ab13md_bound(M, s, info);
      ASSERT_EQ(info, 0) << spec;
      const double ub = mu_upper_bound(M, s).value, lb = mu_lower_bound(M, s).value;
      EXPECT_LE(ub, oracle * (1 + 1e-8)) << spec << " trial " << t;
      EXPECT_LE(lb, oracle * (1 + 1e-9)) << spec << " trial " << t;
      if (!s.has_real_blocks()) {
        EXPECT_NEAR(ub, oracle, 1e-6 * oracle) << spec << " trial " << t;
      }
    }
  }
}

}  // namespace
}  // namespace ambstudio::mu
