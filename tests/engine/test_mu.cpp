// engine/mu against independent references: closed forms (spectral radius, σ̄, rank-one mixed μ), the
// theorem that the D-scaled bound equals μ for at most three full blocks, the appendix C benchmark of
// the reference (root-locus limit K < 2.39, oscillation ≈ 1.3 rad/s, computed here by bisection on the
// closed-loop poles, a second method), and the certificate every lower bound carries (det(I − MΔ) = 0).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "invalid_input.hpp"
#include "lti/analysis.hpp"
#include "lti/frequency_response.hpp"
#include "lti/interconnect.hpp"
#include "mu/appendix_c.hpp"
#include "mu/exact_margin.hpp"
#include "mu/mu_sweep.hpp"
#include "mu/sensitivity.hpp"
#include "mu/square_structure.hpp"

namespace ambstudio::mu {
namespace {

using Eigen::MatrixXcd;
using cd = std::complex<double>;

MatrixXcd random_matrix(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  MatrixXcd M(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) M(r, c) = cd(n(rng), n(rng));
  return M;
}

// Rank one, M = a b*, scalar blocks: I − MΔ is singular iff Σ c_i δ_i = 1 with c_i = conj(b_i) a_i, so
// μ = min over |θ| < π/2 of Σ_i w_i(θ) / cos θ, with w_i = |c_i| for a complex block and |Re(e^{−jθ} c_i)| + ε |c_i|
// for a real one dithered by ε (ε = 0: undithered). A support-function argument; Young 1993 gives the same form
// with x = tan θ. The minimum is taken on 2·half + 1 points of θ.
double rank_one_mu(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b, const std::vector<bool>& complex_block,
                   double eps, int half) {
  double exact = std::numeric_limits<double>::infinity();
  for (int k = -half; k <= half; ++k) {
    const double theta = 0.5 * M_PI * k / (half + 1.0);
    double sum = 0;
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      const cd c = std::conj(b(i)) * a(i);
      sum += complex_block[std::size_t(i)] ? std::abs(c) : std::abs((std::polar(1.0, -theta) * c).real()) + eps * std::abs(c);
    }
    exact = std::min(exact, sum / std::cos(theta));
  }
  return exact;
}

TEST(MuBlockStructure, ParsesAndNamesBadItems) {
  const BlockStructure s = BlockStructure::parse("r2, C1,f4x2");
  EXPECT_EQ(s.text(), "r2,c1,f4x2");
  EXPECT_EQ(s.delta_outputs(), 2 + 1 + 4);
  EXPECT_EQ(s.delta_inputs(), 2 + 1 + 2);
  using testing::invalid_input_message;
  EXPECT_NE(invalid_input_message([] { BlockStructure::parse("q1"); }).find("item 1 'q1'"), std::string::npos);
  EXPECT_NE(invalid_input_message([] { BlockStructure::parse("r1,r0"); }).find("item 2 'r0'"), std::string::npos);
  EXPECT_NE(invalid_input_message([] { BlockStructure::parse("f2"); }).find("fMxN"), std::string::npos);
  EXPECT_NE(invalid_input_message([] { BlockStructure::parse("r1,,c1"); }).find("item 2"), std::string::npos);
  EXPECT_NE(invalid_input_message([&] { s.require_fits(3, 3, "model.json"); }).find("5 outputs and 7 inputs"),
            std::string::npos);
}

// A repeated complex scalar δI: μ = ρ(M); one full block: μ = σ̄(M) (Packard & Doyle 1993, section 3).
TEST(MuBounds, ScalarAndFullBlockClosedForms) {
  std::mt19937_64 rng(1);
  for (int t = 0; t < 10; ++t) {
    const MatrixXcd M = random_matrix(3, 3, rng);
    const double rho = M.eigenvalues().cwiseAbs().maxCoeff();
    const auto s = BlockStructure::parse("c3");
    EXPECT_NEAR(mu_upper_bound(M, s).value, rho, 1e-6 * rho);
    EXPECT_NEAR(mu_lower_bound(M, s).value, rho, 1e-6 * rho);
    const MatrixXcd F = random_matrix(2, 3, rng);  // Δ is 3×2
    const double sv = Eigen::JacobiSVD<MatrixXcd>(F).singularValues()(0);
    const auto f = BlockStructure::parse("f3x2");
    EXPECT_NEAR(mu_upper_bound(F, f).value, sv, 1e-9 * sv);
    EXPECT_NEAR(mu_lower_bound(F, f).value, sv, 1e-9 * sv);
  }
}

// Doyle (1982): for at most three full complex blocks, inf_D σ̄(D M D⁻¹) = μ; so the bounds must meet.
TEST(MuBounds, ThreeFullBlocksBoundsMeet) {
  std::mt19937_64 rng(11);
  for (const char* spec : {"f1x1,f2x2,f1x1", "f2x2,f2x1,f1x2", "f1x1,f1x1,f1x1", "f3x3,f1x1"}) {
    const auto s = BlockStructure::parse(spec);
    for (int t = 0; t < 10; ++t) {
      const MatrixXcd M = random_matrix(s.delta_inputs(), s.delta_outputs(), rng);
      const double ub = mu_upper_bound(M, s).value, lb = mu_lower_bound(M, s).value;
      EXPECT_LE((ub - lb) / ub, 1e-6) << spec << " trial " << t << ": " << lb << " ≤ μ ≤ " << ub;
    }
  }
}

// Reference: the rank-one closed form (rank_one_mu) on a fine θ grid.
TEST(MuBounds, RankOneMixedMatchesClosedForm) {
  std::mt19937_64 rng(5);
  const auto s = BlockStructure::parse("r1,r1,c1,r1");
  for (int t = 0; t < 8; ++t) {
    const Eigen::VectorXcd a = random_matrix(4, 1, rng), b = random_matrix(4, 1, rng);
    const MatrixXcd M = a * b.adjoint();
    const double exact = rank_one_mu(a, b, {false, false, true, false}, 0, 200000);
    const double ub = mu_upper_bound(M, s).value, lb = mu_lower_bound(M, s).value;
    EXPECT_NEAR(ub, exact, 1e-4 * exact) << "trial " << t;
    EXPECT_LE(lb, exact * (1 + 1e-9)) << "trial " << t;
    EXPECT_GE(lb, 0.98 * exact) << "trial " << t;
  }
}

// Any structure: lower ≤ upper, and every lower bound's Δ singularises I − MΔ with ‖Δ‖ = 1/lower.
TEST(MuBounds, LowerBoundIsCertifiedAndBelowUpper) {
  std::mt19937_64 rng(9);
  int certified = 0, total = 0;
  for (const char* spec : {"r1,r1,r1", "r1,c1,f2x2", "r2,c2", "c2,f1x2", "r1,r2,f2x1"}) {
    const auto s = BlockStructure::parse(spec);
    const detail::SquareStructure sq(s);
    for (int t = 0; t < 10; ++t, ++total) {
      const MatrixXcd M = random_matrix(s.delta_inputs(), s.delta_outputs(), rng);
      const double ub = mu_upper_bound(M, s).value;
      const LowerBound lb = mu_lower_bound(M, s);
      EXPECT_LE(lb.value, ub * (1 + 1e-9)) << spec;
      if (lb.value == 0) continue;
      ++certified;
      const MatrixXcd I = MatrixXcd::Identity(M.rows(), M.rows());
      EXPECT_LE(Eigen::JacobiSVD<MatrixXcd>(I - M * lb.perturbation).singularValues().tail(1)(0), 1e-8) << spec;
      // Real blocks stay real, and the norm is the one claimed.
      for (int k = 0; k < s.size(); ++k)
        if (s.blocks()[k].is_real()) {
          const cd d = lb.perturbation(s.output_offset(k), s.input_offset(k));
          EXPECT_LE(std::abs(d.imag()), 1e-12 * std::max(1.0, std::abs(d))) << spec;
        }
      Eigen::MatrixXcd square = Eigen::MatrixXcd::Zero(sq.n, sq.n);
      for (int r = 0; r < sq.n; ++r)
        for (int c = 0; c < sq.n; ++c)
          if (sq.w_of[r] >= 0 && sq.z_of[c] >= 0) square(r, c) = lb.perturbation(sq.w_of[r], sq.z_of[c]);
      EXPECT_NEAR(sq.block_norm(square), 1 / lb.value, 1e-9 / lb.value) << spec;
    }
  }
  EXPECT_GE(certified, total * 8 / 10);  // mixed μ of a complex matrix is rarely 0
}

// Appendix C: K ∈ (0, 2.39) about its midpoint. Two boundaries: DC (K → 0, M → −1) and the phase crossover,
// where |M| = K₀/(K_max − K₀) with K_max from bisection on the closed-loop poles.
TEST(MuSweep, AppendixCBenchmark) {
  double lo = 1, hi = 10;
  for (int i = 0; i < 200; ++i) (lti::is_stable(appendix_c_closed_loop(0.5 * (lo + hi))) ? lo : hi) = 0.5 * (lo + hi);
  const double K_max = lo, K0 = 1.195;
  const ParametricStudy study = appendix_c_study();
  MuSweepOptions o;
  o.fmin_hz = 1e-4, o.fmax_hz = 0.5;
  const MuSweep s = mu_sweep(study.M, study.blocks, o);
  EXPECT_NEAR(s.peak_upper, 1.0, 1e-9);
  EXPECT_NEAR(s.peak_lower, 1.0, 1e-9);
  EXPECT_EQ(s.peak_upper_frequency_hz, 0.0);
  EXPECT_TRUE(s.verification.verified) << s.verification.distance;
  EXPECT_NEAR(s.margin, 1.0, 1e-9);
  // The spike at the phase crossover is found by the refinement, not the grid.
  double spike = 0, spike_f = 0;
  for (const auto& p : s.points)
    if (p.frequency_hz > 0.1 && p.lower > spike) spike = p.lower, spike_f = p.frequency_hz;
  EXPECT_NEAR(spike, K0 / (K_max - K0), 1e-7);
  EXPECT_NEAR(2 * M_PI * spike_f, 1.3248, 1e-3);
  o.refine = false;
  double grid_spike = 0;
  for (const auto& p : mu_sweep(study.M, study.blocks, o).points)
    if (p.frequency_hz > 0.1) grid_spike = std::max(grid_spike, p.lower);
  EXPECT_LT(grid_spike, 0.5 * spike) << "the grid alone should miss a zero-width real-μ spike";
  // Exact margin: δ = −1 (K = 0) is the nearer boundary; the other is (K_max − K₀)/K₀.
  const ExactMargin exact = exact_real_margin(study.M, study.blocks);
  ASSERT_TRUE(exact.found);
  EXPECT_NEAR(exact.value, 1.0, 1e-8);
}

TEST(MuSweep, BadInputIsNamed) {
  const ParametricStudy study = appendix_c_study();
  using testing::invalid_input_message;
  EXPECT_NE(invalid_input_message([&] { mu_sweep(study.M, BlockStructure::parse("r2"), {}); }).find("2 outputs"), std::string::npos);
  MuSweepOptions beyond;
  beyond.fmin_hz = 0.6, beyond.fmax_hz = 2;  // above the 0.5 Hz Nyquist frequency of T = 1 s
  EXPECT_NE(invalid_input_message([&] { mu_sweep(study.M, study.blocks, beyond); }).find("Nyquist"), std::string::npos);
  MuSweepOptions negative;
  negative.resonance_damping = -0.1;
  EXPECT_NE(invalid_input_message([&] { mu_sweep(study.M, study.blocks, negative); }).find("resonance_damping"), std::string::npos);
  const lti::StateSpace unstable(Eigen::MatrixXd::Constant(1, 1, 0.5), Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                 Eigen::MatrixXd::Zero(1, 1));
  EXPECT_THROW(mu_sweep(unstable, BlockStructure::parse("r1"), {}), NumericalFailure);
  EXPECT_THROW(exact_real_margin(unstable, BlockStructure::parse("r1")), NumericalFailure);
  EXPECT_NE(invalid_input_message([&] { exact_real_margin(study.M, BlockStructure::parse("c1")); }).find("real"), std::string::npos);
  Eigen::MatrixXcd nan = Eigen::MatrixXcd::Zero(1, 1);
  nan(0, 0) = cd(std::nan(""), 0);
  EXPECT_NE(invalid_input_message([&] { mu_upper_bound(nan, BlockStructure::parse("r1")); }).find("non-finite"), std::string::npos);
}

// A second-order continuous loop with one real parameter whose boundary is known in closed form:
// M = −k/(s² + a s + b + k)... closed with δ: s² + a s + b + k(1 + δ) stays stable while b + k(1+δ) > 0,
// i.e. δ > −(b + k)/k; the exact margin is (b + k)/k when that is below the other side (none here).
TEST(MuSweep, ContinuousExactMarginClosedForm) {
  const double a = 2, b = 1, k = 3;
  // x' = A x + B w, z = C x: the loop of 1/(s² + a s + b) with gain k, δ scaling the gain: z = −k y.
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2), D = Eigen::MatrixXd::Zero(1, 1);
  A << 0, 1, -(b + k), -a;
  B << 0, 1;
  C << -k, 0;
  const lti::StateSpace M(A, B, C, D);
  const ExactMargin e = exact_real_margin(M, BlockStructure::parse("r1"));
  ASSERT_TRUE(e.found);
  EXPECT_NEAR(e.value, (b + k) / k, 1e-8);
  EXPECT_NEAR(e.crossing_frequency_hz, 0.0, 1e-6);  // a real pole through s = 0
  MuSweepOptions o;
  o.fmin_hz = 1e-4, o.fmax_hz = 10;
  const MuSweep s = mu_sweep(M, BlockStructure::parse("r1"), o);
  EXPECT_NEAR(s.peak_upper, k / (b + k), 1e-9);  // at DC, |M(0)| = k/(b + k)
  EXPECT_NEAR(1 / s.peak_upper, e.value, 1e-8);
}

// A lightly damped mode m of M whose resonance falls between two grid points, beside a low-pass channel
// h/(1 + s/a) (its discrete twin) that holds the grid's peak at DC, so the golden section about the grid
// peak never looks at the mode. M = diag(m, h) with c1,c1: det(I − MΔ) = (1 − m δ₁)(1 − h δ₂), so
// μ = max(|m|, |h|) exactly. h is a twentieth of m's peak: above the ≈ 1/70 of it the grid sees.
lti::StateSpace beside_low_pass(const Eigen::Matrix2d& A, const Eigen::Vector2d& b, const Eigen::RowVector2d& c,
                                double h, double Ts) {
  const double a = Ts > 0 ? 0.5 : 1.0;  // pole at z = 0.5 or s = −1: real, no resonance
  Eigen::MatrixXd ah(1, 1), bh(1, 1), ch(1, 1), dh = Eigen::MatrixXd::Zero(1, 1);
  ah << (Ts > 0 ? a : -a), bh << 1, ch << h * (Ts > 0 ? 1 - a : a);
  return lti::append(lti::StateSpace(A, b, c, Eigen::MatrixXd::Zero(1, 1), Ts), lti::StateSpace(ah, bh, ch, dh, Ts));
}

// The geometric midpoint of the two grid frequencies about f: the farthest a frequency can be from both.
double between_grid_points(const MuSweepOptions& o, double f) {
  const std::vector<double> grid = lti::logspace_hz(o.fmin_hz, o.fmax_hz, o.points);
  const auto k = std::size_t(std::lower_bound(grid.begin(), grid.end(), f) - grid.begin());
  return std::sqrt(grid[k - 1] * grid[k]);
}

// m = ω²/(s² + 2ζωs + ω²), ζ = 1e-4: closed form peak 1/(2ζ√(1 − ζ²)) at ω√(1 − 2ζ²).
TEST(MuSweep, LightlyDampedModeBetweenGridPoints) {
  const double zeta = 1e-4, peak = 1 / (2 * zeta * std::sqrt(1 - zeta * zeta));
  MuSweepOptions o;
  const double w = 2 * M_PI * between_grid_points(o, 3.0);
  Eigen::Matrix2d A;
  A << 0, 1, -w * w, -2 * zeta * w;
  const lti::StateSpace M = beside_low_pass(A, Eigen::Vector2d(0, 1), Eigen::RowVector2d(w * w, 0), peak / 20, 0);
  const MuSweep s = mu_sweep(M, BlockStructure::parse("c1,c1"), o);
  EXPECT_NEAR(s.peak_upper / peak, 1, 1e-6);
  EXPECT_NEAR(s.peak_lower / peak, 1, 1e-6);
  EXPECT_NEAR(2 * M_PI * s.peak_upper_frequency_hz / (w * std::sqrt(1 - 2 * zeta * zeta)), 1, 1e-5);
  EXPECT_TRUE(s.verification.verified) << s.verification.distance;
  o.resonance_damping = 0;  // the grid alone: its peak is h's DC gain
  EXPECT_NEAR(mu_sweep(M, BlockStructure::parse("c1,c1"), o).peak_upper / peak, 1.0 / 20, 1e-9);
}

// Reference: closed form. M = diag(m(s), 2) with m = 1/(s + 1) and two complex scalar blocks: μ(M(jω)) =
// max(|m(jω)|, 2) = 2 at every frequency, carried by the static channel, whose worst δ = 1/2 makes I − DΔ
// singular: the loop closed with it is not well posed, which destabilises it at every frequency. The sweep
// threw "I − D Δ is singular" from its verification before; it must report the peak and say so.
TEST(MuSweep, APeakInTheFeedthroughIsReportedAsAnIllPosedLoop) {
  const lti::StateSpace M((Eigen::MatrixXd(1, 1) << -1).finished(), (Eigen::MatrixXd(1, 2) << 1, 0).finished(),
                          (Eigen::MatrixXd(2, 1) << 1, 0).finished(), (Eigen::MatrixXd(2, 2) << 0, 0, 0, 2).finished(), 0);
  const MuSweep s = mu_sweep(M, BlockStructure::parse("c1,c1"), {});
  EXPECT_NEAR(s.peak_upper, 2, 1e-9);
  EXPECT_NEAR(s.peak_lower, 2, 1e-9);
  EXPECT_FALSE(s.verification.well_posed);
  EXPECT_TRUE(s.verification.verified);
  EXPECT_FALSE(well_posed(M, s.worst_perturbation));
  EXPECT_THROW(closed_loop_poles(M, s.worst_perturbation), NumericalFailure);
}

// The same on the unit circle: m = 1/((z − p)(z − p̄)), p = r e^{jθ}. |m(e^{jΩ})|⁻² = (1 + r² − 2r cos(Ω − θ))
// (1 + r² − 2r cos(Ω + θ)) is a quadratic in cos Ω whose minimum sin²θ (1 − r²)² gives the closed form peak
// 1/(sin θ (1 − r²)) at cos Ω = (1 + r²) cos θ/(2r). r = 1 − 5e-5 at θ ≈ 0.5 is ζ ≈ 1e-4 (−ln r/θ).
TEST(MuSweep, LightlyDampedDiscreteModeBetweenGridPoints) {
  const double Ts = 1e-3, r = 1 - 5e-5;
  MuSweepOptions o;
  o.fmin_hz = 0.1, o.fmax_hz = 0.5 / Ts;
  const double theta = 2 * M_PI * between_grid_points(o, 80) * Ts, peak = 1 / (std::sin(theta) * (1 - r * r));
  Eigen::Matrix2d A;  // companion form of z² − 2r cos θ z + r²
  A << 0, 1, -r * r, 2 * r * std::cos(theta);
  const lti::StateSpace M = beside_low_pass(A, Eigen::Vector2d(0, 1), Eigen::RowVector2d(1, 0), peak / 20, Ts);
  const MuSweep s = mu_sweep(M, BlockStructure::parse("c1,c1"), o);
  EXPECT_NEAR(s.peak_upper / peak, 1, 1e-6);
  EXPECT_NEAR(s.peak_lower / peak, 1, 1e-6);
  EXPECT_NEAR(2 * M_PI * s.peak_upper_frequency_hz * Ts / std::acos((1 + r * r) * std::cos(theta) / (2 * r)), 1, 1e-5);
  EXPECT_TRUE(s.verification.verified) << s.verification.distance;
}

// Section 5.2.1's dithering on a SISO loop: with δ real and εγ complex (|δ|, |γ| ≤ t) to reach 1/m, the
// dithered μ of m is 1/t for the smallest t with dist(1/m, [−t, t]) ≤ εt (a closed-form distance, and
// feasibility grows with t), found here by bisection on t: an independent reference for every grid point.
double siso_dithered_mu(cd m, double eps) {
  const cd z = 1.0 / m;
  auto gap = [&](double t) { return std::hypot(std::max(std::abs(z.real()) - t, 0.0), z.imag()) - eps * t; };
  double lo = 0, hi = 1;
  while (gap(hi) > 0) hi *= 2;
  for (int i = 0; i < 200; ++i) (gap(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  return 1 / hi;
}

// Appendix C on the grid alone: its real-μ spike K₀/(K_max − K₀) (K_max by bisection on the closed-loop
// poles, as in AppendixCBenchmark) has zero width, so the real lower bound on the grid misses it; dithered
// by ε = 1 %, the bound of the dithered μ is a hill the grid lands on. It is a bound of the dithered μ (each
// point below siso_dithered_mu and below the dithered problem's own upper bound), not of the real μ: off
// the spike the real μ is 0 and the dithered bound is not. The real bounds and margin do not change.
TEST(MuDither, AppendixCGridFindsTheSpikeTheRealBoundMisses) {
  double lo = 1, hi = 10;
  for (int i = 0; i < 200; ++i) (lti::is_stable(appendix_c_closed_loop(0.5 * (lo + hi))) ? lo : hi) = 0.5 * (lo + hi);
  const double spike = 1.195 / (lo - 1.195), eps = 0.01;
  const ParametricStudy study = appendix_c_study();
  MuSweepOptions o;
  o.fmin_hz = 1e-4, o.fmax_hz = 0.5, o.refine = false;
  const MuSweep plain = mu_sweep(study.M, study.blocks, o);
  o.lower.dither = eps;
  const MuSweep s = mu_sweep(study.M, study.blocks, o);
  EXPECT_EQ(s.peak_upper, plain.peak_upper);
  EXPECT_EQ(s.margin, plain.margin);
  const lti::TransferMatrixEvaluator tf(study.M);
  double dithered_near = 0, real_near = 0;
  int above_real_upper = 0;
  for (const auto& p : s.points) {
    const Eigen::MatrixXcd m = tf.at_frequency(p.frequency_hz);
    const double exact = siso_dithered_mu(m(0, 0), eps);
    EXPECT_LE(p.dithered_lower, exact * (1 + 1e-9)) << p.frequency_hz;
    EXPECT_GE(p.dithered_lower, 0.99 * exact) << p.frequency_hz;  // the search converges on the dithered problem
    EXPECT_GE(p.dithered_lower, p.lower) << p.frequency_hz;
    const DitheredProblem d = dithered_problem(m, study.blocks, eps);
    EXPECT_LE(p.dithered_lower, mu_upper_bound(d.M, d.structure).value * (1 + 1e-9)) << p.frequency_hz;
    if (p.dithered_lower > p.upper * (1 + 1e-6)) ++above_real_upper;
    if (p.frequency_hz > 0.1) dithered_near = std::max(dithered_near, p.dithered_lower), real_near = std::max(real_near, p.lower);
  }
  EXPECT_LT(real_near, 0.5 * spike);                   // the plain bound misses the spike
  EXPECT_NEAR(dithered_near, spike, 2 * eps * spike);  // 0.98820 against 0.99671
  EXPECT_LT(std::abs(dithered_near - spike), std::abs(real_near - spike));
  EXPECT_GT(above_real_upper, 900);  // not a bound of the real μ
  EXPECT_NEAR(s.peak_dithered_lower, 1 + eps, 1e-9);  // at DC, M = −1: (1 + ε) |m| for a real m
}

// Rank one, M = a b*, structure r1,r1,r1: dithering appends c1 blocks fed by ε times the same inputs, which
// keeps M_aug rank one, so the closed form (rank_one_mu) gives the dithered μ:
// min over θ of Σ (|Re(e^{−jθ} c_i)| + ε |c_i|) / cos θ. The dithered bound must lie below it and near it,
// its Δ must singularise I − MΔ with real-block entries δ + εγ (|Im| ≤ ε‖Δ‖), and the real bound must not drop.
TEST(MuDither, RankOneRealMatchesTheDitheredClosedForm) {
  std::mt19937_64 rng(5);
  const auto s = BlockStructure::parse("r1,r1,r1");
  const double eps = 0.05;
  for (int t = 0; t < 6; ++t) {
    const Eigen::VectorXcd a = random_matrix(3, 1, rng), b = random_matrix(3, 1, rng);
    const MatrixXcd M = a * b.adjoint();
    const double exact = rank_one_mu(a, b, {false, false, false}, eps, 100000);
    LowerBoundOptions o;
    const LowerBound plain = mu_lower_bound(M, s, o);
    o.dither = eps;
    const LowerBound lb = mu_lower_bound(M, s, o);
    EXPECT_LE(lb.dithered_value, exact * (1 + 1e-6)) << "trial " << t;  // the θ grid's minimum is a hair high
    EXPECT_GE(lb.dithered_value, 0.95 * exact) << "trial " << t;
    EXPECT_GE(lb.value, plain.value) << "trial " << t;
    const DitheredProblem d = dithered_problem(M, s, eps);
    const double ub = mu_upper_bound(d.M, d.structure).value;  // exact for rank one; the optimiser's stop
    EXPECT_GE(ub, exact * (1 - 1e-6)) << "trial " << t;          // leaves it up to 2e-4 high here
    EXPECT_LE(ub, exact * (1 + 1e-3)) << "trial " << t;
    const MatrixXcd I = MatrixXcd::Identity(3, 3);
    EXPECT_LE(Eigen::JacobiSVD<MatrixXcd>(I - M * lb.dithered_perturbation).singularValues()(2), 1e-8) << "trial " << t;
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(lb.dithered_perturbation(i, i).imag()), eps / lb.dithered_value * (1 + 1e-9));
  }
}

TEST(MuDither, BadDitherIsNamed) {
  using testing::invalid_input_message;
  const MatrixXcd M = MatrixXcd::Identity(1, 1);
  LowerBoundOptions o;
  o.dither = -0.1;
  EXPECT_NE(invalid_input_message([&] { mu_lower_bound(M, BlockStructure::parse("r1"), o); }).find("dither"), std::string::npos);
  o.dither = 0.05;
  EXPECT_NE(invalid_input_message([&] { mu_lower_bound(M, BlockStructure::parse("c1"), o); }).find("no real block"), std::string::npos);
  MuSweepOptions so;
  so.lower.dither = 2;
  const ParametricStudy study = appendix_c_study();
  EXPECT_NE(invalid_input_message([&] { mu_sweep(study.M, study.blocks, so); }).find("--dither"), std::string::npos);
}

}  // namespace
}  // namespace ambstudio::mu

namespace ambstudio::mu {
namespace {

// PD control of a double integrator, L = k(s + z)/s²: S = s²/(s² + ks + kz), |S(jω)|² = ω⁴/((kz − ω²)² + k²ω²),
// whose peak is found here on a dense grid (an independent second method) and must match the H∞ route.
TEST(Sensitivity, PeakAndZoneOfAPdLoop) {
  const double k = 1.2, z = 2.0;
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2), D = Eigen::MatrixXd::Zero(1, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  C << k * z, k;
  const lti::StateSpace L(A, B, C, D);
  double peak = 0, at = 0;
  for (int i = 1; i <= 2000000; ++i) {
    const double w = 1e-3 * i * 0.01;  // 1e-5 … 20 rad/s
    const double s2 = w * w * w * w / ((k * z - w * w) * (k * z - w * w) + k * k * w * w);
    if (s2 > peak) peak = s2, at = w;
  }
  const SensitivityReport r = sensitivity_report(L);
  EXPECT_NEAR(r.mimo.peak_db, 10 * std::log10(peak), 1e-6);
  EXPECT_NEAR(2 * M_PI * r.mimo.frequency_hz, at, 1e-3);
  ASSERT_EQ(r.axes.size(), 1u);
  EXPECT_NEAR(r.axes[0].peak_db, r.mimo.peak_db, 1e-9);
  EXPECT_EQ(r.mimo.zone, iso_zone(r.mimo.peak_db, {}));
  EXPECT_EQ(iso_zone(7.9, {}), 'A');
  EXPECT_EQ(iso_zone(9.0, {}), 'B');
  EXPECT_EQ(iso_zone(9.0, {9.5, 12, 14}), 'A');  // the published standard's A/B limit
  EXPECT_EQ(iso_zone(13.0, {}), 'C');
  EXPECT_EQ(iso_zone(14.5, {}), 'D');
  using testing::invalid_input_message;
  EXPECT_NE(invalid_input_message([&] { sensitivity_report(L, {12, 8, 14}); }).find("A/B < B/C"), std::string::npos);
  const lti::StateSpace unstable_loop(A, B, -C, D);  // positive feedback: unstable closed loop
  EXPECT_THROW(sensitivity_report(unstable_loop), NumericalFailure);
}

}  // namespace
}  // namespace ambstudio::mu
