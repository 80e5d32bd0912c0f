// Seeded systems for the Octave cross-check (outside CI): writes every system and our H∞ norms and margins
// as text, for scripts/oracles/lti_vs_octave.m to compare against Octave's control package.
// Build and run from the repository root after building the engine (see lti_vs_octave.m):
//   g++ -std=c++20 -O2 -I engine -I /usr/include/eigen3 scripts/oracles/lti_oracle.cpp \
//       build/engine/libambengine.a -o build/lti_oracle && build/lti_oracle build/oracle
#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <random>
#include <string>

#include "lti/conversions.hpp"
#include "lti/frequency_response.hpp"
#include "lti/margins.hpp"
#include "lti/norms.hpp"

using namespace ambstudio::lti;
using Eigen::MatrixXd;

namespace {

// Identical to random_system in tests/bench/bench_lti.cpp, so that Octave times the benchmark's system.
StateSpace bench_system(int n, int m, int p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  MatrixXd A = MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  A -= (Eigen::EigenSolver<MatrixXd>(A).eigenvalues().real().maxCoeff() + 0.5) * MatrixXd::Identity(n, n);
  return StateSpace(A, MatrixXd::NullaryExpr(n, m, [&] { return g(rng); }),
                    MatrixXd::NullaryExpr(p, n, [&] { return g(rng); }), MatrixXd::Zero(p, m));
}

// A stable system with `modes` lightly damped modes (ζ log-uniform in [1e-3, 5e-2], natural frequencies
// log-uniform in [0.1, 100] rad/s) and `reals` real poles, in random coordinates; D random if with_d.
StateSpace modal_system(std::mt19937& rng, int modes, int reals, int m, int p, bool with_d) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 2 * modes + reals;
  MatrixXd A = MatrixXd::Zero(n, n);
  for (int i = 0; i < modes; ++i) {
    const double w = std::pow(10.0, -1 + 3 * u(rng)), z = 1e-3 * std::pow(50.0, u(rng));
    A.block(2 * i, 2 * i, 2, 2) << 0, w, -w, -2 * z * w;
  }
  for (int i = 0; i < reals; ++i) A(2 * modes + i, 2 * modes + i) = -std::pow(10.0, -1 + 3 * u(rng));
  const MatrixXd T = MatrixXd::Identity(n, n) + 0.3 * MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  const MatrixXd Ti = T.inverse();
  MatrixXd D = MatrixXd::Zero(p, m);
  if (with_d) D = 0.5 * MatrixXd::NullaryExpr(p, m, [&] { return g(rng); });
  return StateSpace(T * A * Ti, T * MatrixXd::NullaryExpr(n, m, [&] { return g(rng); }),
                    MatrixXd::NullaryExpr(p, n, [&] { return g(rng); }) * Ti, D);
}

void write_matrix(std::ostream& o, const MatrixXd& M) {
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) o << (j ? " " : "") << M(i, j);
    o << '\n';
  }
}

void write_system(std::ostream& o, const std::string& name, const StateSpace& s) {
  o << name << ' ' << s.Ts() << ' ' << s.num_states() << ' ' << s.num_inputs() << ' ' << s.num_outputs() << '\n';
  write_matrix(o, s.A());
  write_matrix(o, s.B());
  write_matrix(o, s.C());
  write_matrix(o, s.D());
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "oracle";
  std::filesystem::create_directories(dir);
  std::ofstream sys(dir / "systems.txt"), norms(dir / "our_norms.txt"), marg(dir / "our_margins.txt"),
      bench(dir / "bench_system.txt");
  for (auto* f : {&sys, &norms, &marg, &bench}) f->precision(17);
  write_system(bench, "bench", bench_system(50, 4, 4, 4));
  {
    PeakGainOptions tight;
    tight.relative_tolerance = 1e-10;
    std::ofstream(dir / "our_bench.txt") << std::setprecision(17) << hinf_norm(bench_system(50, 4, 4, 4), tight).value << '\n';
  }

  std::mt19937 rng(15);
  std::uniform_int_distribution<int> io(1, 3), nm(1, 6), nr(0, 4);
  PeakGainOptions o;
  o.relative_tolerance = 1e-10;
  // 40 H∞ cases: 20 continuous, 20 discrete (ZOH at a period putting modes from near DC to near Nyquist).
  for (int k = 0; k < 40; ++k) {
    StateSpace s = modal_system(rng, nm(rng), nr(rng), io(rng), io(rng), k % 2 == 1);
    if (k >= 20) s = c2d(s, std::pow(10.0, -3 + 2.5 * (k - 20) / 19.0));
    const std::string name = "hinf" + std::to_string(k);
    write_system(sys, name, s);
    const PeakGain r = hinf_norm(s, o);
    norms << name << ' ' << r.value << ' ' << 2 * std::numbers::pi * r.peak_frequency_hz << ' ' << r.iterations << '\n';
  }
  // 20 SISO loops: a modal plant scaled so that |L| = 1 near a random frequency; 10 continuous, 10 discrete.
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 20; ++k) {
    StateSpace g = modal_system(rng, nm(rng), 1 + nr(rng), 1, 1, false);
    if (k >= 10) g = c2d(g, 0.01 * std::pow(10.0, u(rng)));
    const double f = (g.is_discrete() ? 0.4 / g.Ts() : 50.0) * std::pow(10.0, -2 * u(rng)) / (2 * std::numbers::pi);
    // Positive DC gain: Octave's margin ignores ω = 0, where a negative L(0) is a phase crossover (MATLAB).
    const double sign = TransferMatrixEvaluator(g).at_frequency(0.0)(0, 0).real() < 0 ? -1.0 : 1.0;
    const double scale = sign / std::abs(TransferMatrixEvaluator(g).at_frequency(f)(0, 0));
    const StateSpace L(g.A(), g.B() * scale, g.C(), g.D() * scale, g.Ts());
    const std::string name = "loop" + std::to_string(k);
    write_system(sys, name, L);
    const StabilityMargins m = margins(L);
    const AllMargins all = all_margins(L);
    marg << name << ' ' << m.gain_margin << ' ' << 2 * std::numbers::pi * m.phase_crossover_hz << ' '
         << m.phase_margin_deg << ' ' << 2 * std::numbers::pi * m.gain_crossover_hz << ' ' << all.gain_margins.size();
    for (const auto& c : all.gain_margins) marg << ' ' << c.gain_margin << ' ' << 2 * std::numbers::pi * c.frequency_hz;
    marg << ' ' << all.phase_margins.size();
    for (const auto& c : all.phase_margins) marg << ' ' << c.phase_margin_deg << ' ' << 2 * std::numbers::pi * c.frequency_hz;
    marg << '\n';
  }
  std::cout << "wrote " << dir << "/{systems,our_norms,our_margins,bench_system}.txt\n";
}
