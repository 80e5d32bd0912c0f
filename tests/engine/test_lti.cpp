// LTI core against closed forms: appendix A (A.7), appendix B (B.7), appendix C (C.1)/(C.2), textbook norms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/errors.hpp"
#include "io/model_file.hpp"
#include "lti/analysis.hpp"
#include "lti/conversions.hpp"
#include "lti/diagram.hpp"
#include "lti/frequency_response.hpp"
#include "lti/interconnect.hpp"
#include "lti/margins.hpp"
#include "lti/norms.hpp"
#include "lti/simulate.hpp"
#include "lti/transfer_function.hpp"

using namespace ambstudio;
using namespace ambstudio::lti;
using Eigen::MatrixXd;
using cd = std::complex<double>;

namespace {

MatrixXd M(std::initializer_list<std::initializer_list<double>> rows) {
  MatrixXd m(rows.size(), rows.begin()->size());
  int i = 0;
  for (auto r : rows) {
    int j = 0;
    for (double v : r) m(i, j++) = v;
    ++i;
  }
  return m;
}

StateSpace siso(const std::vector<double>& num, const std::vector<double>& den, double Ts = 0) {
  return to_state_space(TransferFunction{num, den, Ts});
}

// Reference (C.1): G_P(z) = (0.368 z + 0.264)/(z² − 1.368 z + 0.368), T = 1 s.
StateSpace appendix_c_plant() { return siso({0.368, 0.264}, {1.0, -1.368, 0.368}, 1.0); }

bool closed_loop_stable(double K) {
  return is_stable(feedback(series(StateSpace::gain(M({{K}}), 1.0), appendix_c_plant()), StateSpace::gain(M({{1.0}}), 1.0)));
}

StateSpace random_stable(int n, int m, int p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  MatrixXd A = MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  // Shift the spectrum into the left half plane.
  Eigen::EigenSolver<MatrixXd> es(A);
  const double shift = es.eigenvalues().real().maxCoeff() + 0.3;
  A -= shift * MatrixXd::Identity(n, n);
  return StateSpace(A, MatrixXd::NullaryExpr(n, m, [&] { return g(rng); }),
                    MatrixXd::NullaryExpr(p, n, [&] { return g(rng); }), MatrixXd::NullaryExpr(p, m, [&] { return 0.3 * g(rng); }));
}

double dense_peak(const StateSpace& s, double fmin, double fmax, int n) {
  double best = 0;
  TransferMatrixEvaluator G(s);
  for (int k = 0; k < n; ++k) {
    const double f = fmin * std::pow(fmax / fmin, double(k) / (n - 1));
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(G.at_frequency(f));
    best = std::max(best, svd.singularValues()(0));
  }
  return best;
}

}  // namespace

TEST(StateSpace, RejectsWrongMatrixSizesAndNaN) {
  EXPECT_THROW(StateSpace(MatrixXd::Zero(2, 3), MatrixXd::Zero(2, 1), MatrixXd::Zero(1, 2), MatrixXd::Zero(1, 1)), InvalidInput);
  EXPECT_THROW(StateSpace(MatrixXd::Zero(2, 2), MatrixXd::Zero(3, 1), MatrixXd::Zero(1, 2), MatrixXd::Zero(1, 1)), InvalidInput);
  EXPECT_THROW(StateSpace(MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 1), MatrixXd::Zero(1, 2), MatrixXd::Zero(2, 1)), InvalidInput);
  MatrixXd A = MatrixXd::Zero(1, 1);
  A(0, 0) = std::nan("");
  EXPECT_THROW(StateSpace(A, MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1)), InvalidInput);
  EXPECT_THROW(StateSpace(MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1), -1.0), InvalidInput);
  try {
    StateSpace(MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 1), MatrixXd::Zero(1, 3), MatrixXd::Zero(1, 1));
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("matrix C"), std::string::npos) << e.what();
  }
}

// Appendix A, (A.1) → (A.7): the ZOH discretization of the 1-DOF AMB plant in differential driving mode.
TEST(Conversions, ZohOfOneDofPlantMatchesAppendixA) {
  const double ks = 1.3e5, ki = 28.0, m = 1.2, T = 1.0 / 71.4e3 * 10;  // any positive values work
  const StateSpace plant(M({{0, 1}, {2 * ks / m, 0}}), M({{0}, {2 * ki / m}}), M({{1, 0}}), M({{0}}));
  const StateSpace d = c2d(plant, T);
  const double a = std::sqrt(2 * ks / m) * T;
  // (A.7): G(z) = (ki/ks)(cosh a − 1)(z + 1)/((z − e^a)(z − e^{−a})).
  auto closed_form = [&](cd z) { return (ki / ks) * (std::cosh(a) - 1.0) * (z + 1.0) / ((z - std::exp(a)) * (z - std::exp(-a))); };
  TransferMatrixEvaluator G(d);
  for (cd z : {cd(0.3, 0.4), cd(-0.7, 0.1), cd(2.0, -1.0), std::polar(1.0, 0.01), std::polar(1.0, 2.5)})
    EXPECT_NEAR(std::abs(G.at(z)(0, 0) - closed_form(z)) / std::abs(closed_form(z)), 0.0, 1e-10);
  // (A.8): poles e^{±√(2ks/m) T}.
  const auto p = poles(d);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0].real(), std::exp(-a), 1e-12);
  EXPECT_NEAR(p[1].real(), std::exp(a), 1e-12);
}

// Appendix B, (B.7): near z = 1 a z-plane perturbation is amplified by ≈ the sampling frequency in d2c.
TEST(Conversions, D2cAmplifiesPerturbationsNearOneBySamplingFrequency) {
  const double fs = 20e3, T = 1 / fs, z0 = 0.9995, dz = 1e-7;
  auto s_of = [&](double z) { return poles(d2c(StateSpace(M({{z}}), M({{1}}), M({{1}}), M({{0}}), T)))[0].real(); };
  const double gain = std::abs(s_of(z0 + dz) - s_of(z0)) / dz;
  EXPECT_NEAR(gain / fs, 1.0 / z0, 1e-3);  // (B.5) gives 1/(T z0), → 1/T at z0 → 1
  EXPECT_NEAR(gain / fs, 1.0, 1e-3);
}

TEST(Conversions, C2dD2cRoundTrip) {
  const StateSpace s = random_stable(6, 2, 3, 7);
  for (auto method : {Discretization::ZeroOrderHold, Discretization::Tustin}) {
    ConversionOptions o;
    o.method = method;
    const StateSpace back = d2c(c2d(s, 1e-3, o), o);
    const auto f = logspace_hz(0.01, 100, 50);
    const auto a = frequency_response(s, f), b = frequency_response(back, f);
    for (size_t k = 0; k < f.size(); ++k) EXPECT_LT((a.values[k] - b.values[k]).norm(), 1e-8 * a.values[k].norm());
  }
}

TEST(Conversions, TustinPrewarpMatchesAtTheChosenFrequency) {
  const StateSpace s = siso({1.0}, {1.0, 0.2, 400.0});  // resonance at 20 rad/s ≈ 3.18 Hz
  ConversionOptions o{Discretization::Tustin, 3.0};
  const StateSpace d = c2d(s, 0.05, o);
  EXPECT_NEAR(std::abs(TransferMatrixEvaluator(d).at_frequency(3.0)(0, 0) - TransferMatrixEvaluator(s).at_frequency(3.0)(0, 0)), 0.0, 1e-12);
}

TEST(Conversions, D2cRejectsNegativeRealPole) {
  const StateSpace d(M({{-0.5}}), M({{1}}), M({{1}}), M({{0}}), 0.01);
  try {
    d2c(d);
    FAIL();
  } catch (const NumericalFailure& e) {
    EXPECT_NE(std::string(e.what()).find("negative real axis"), std::string::npos);
  }
  ConversionOptions tustin{Discretization::Tustin, 0.0};
  EXPECT_NO_THROW(d2c(d, tustin));
  EXPECT_THROW(d2c(StateSpace(M({{-1.0}}), M({{1}}), M({{1}}), M({{0}}), 0.01), tustin), NumericalFailure);
}

// Appendix C: stable exactly for 0 < K < 2.39, oscillating near 1.32 rad/s at the limit.
TEST(AppendixC, GainRangeAndOscillationFrequency) {
  EXPECT_TRUE(closed_loop_stable(0.01));
  EXPECT_TRUE(closed_loop_stable(1.0));
  double lo = 1.0, hi = 5.0;
  for (int i = 0; i < 60; ++i) ((closed_loop_stable(0.5 * (lo + hi))) ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(lo, 2.39, 0.005);
  EXPECT_NEAR(lo, (1.0 - 0.368) / 0.264, 1e-9);  // Jury: constant term 0.368 + 0.264 K reaches 1
  const StateSpace limit = feedback(series(StateSpace::gain(M({{lo}}), 1.0), appendix_c_plant()), StateSpace::gain(M({{1.0}}), 1.0));
  const auto p = poles(limit);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(std::abs(p[1]), 1.0, 1e-8);
  EXPECT_NEAR(std::abs(std::arg(p[1])), 1.32, 0.01);  // rad/sample, T = 1 s
}

// (C.2) with the numerator's leading coefficient 13 (the reference's "3s²" is a transcription slip):
// the Tustin image of (C.1) is −½ (13 s² + 132 s − 316)/(171 s² + 158 s).
TEST(AppendixC, TustinTransformIsC2) {
  ConversionOptions o{Discretization::Tustin, 0.0};
  const StateSpace gs = d2c(appendix_c_plant(), o);
  const auto tf = to_transfer_function(gs);
  EXPECT_TRUE(tf.quality.warning.empty()) << tf.quality.warning;
  auto c2 = [](cd s) { return -0.5 * (13.0 * s * s + 132.0 * s - 316.0) / (171.0 * s * s + 158.0 * s); };
  for (cd s : {cd(0.1, 0.3), cd(1, 1), cd(-2, 5), cd(0, 0.7)})
    EXPECT_NEAR(std::abs(tf.value(s) - c2(s)) / std::abs(c2(s)), 0.0, 1e-9);
  // Normalized coefficients: den = s² + (158/171) s, num = −½(13 s² + 132 s − 316)/171.
  ASSERT_EQ(tf.value.den.size(), 3u);
  ASSERT_EQ(tf.value.num.size(), 3u);
  EXPECT_NEAR(tf.value.den[1], 158.0 / 171.0, 1e-12);
  EXPECT_NEAR(tf.value.den[2], 0.0, 1e-12);
  EXPECT_NEAR(tf.value.num[0], -6.5 / 171.0, 1e-12);
  EXPECT_NEAR(tf.value.num[1], -66.0 / 171.0, 1e-12);
  EXPECT_NEAR(tf.value.num[2], 158.0 / 171.0, 1e-12);
}

TEST(Analysis, ZerosPolesDcGain) {
  // (s + 2)/((s + 1)(s + 3)): zero −2, poles −1, −3, DC gain 2/3.
  const StateSpace s = siso({1, 2}, {1, 4, 3});
  const auto z = transmission_zeros(s);
  ASSERT_EQ(z.size(), 1u);
  EXPECT_NEAR(z[0].real(), -2.0, 1e-10);
  const auto p = poles(s);
  EXPECT_NEAR(p[0].real(), -3.0, 1e-12);
  EXPECT_NEAR(p[1].real(), -1.0, 1e-12);
  EXPECT_NEAR(dc_gain(s)(0, 0), 2.0 / 3.0, 1e-12);
  EXPECT_THROW(dc_gain(siso({1}, {1, 0})), NumericalFailure);
  EXPECT_TRUE(is_stable(s));
  EXPECT_FALSE(is_stable(siso({1}, {1, -1})));
}

// A loop identified by identify-amb (the self-sensing chain, 14 states): metres beside gains of 1e5 A/m make
// I − A singular to rcond 7e-19 unbalanced. Its DC gain from the x reference to x is 1 (closed form: the PID's
// integral action on the sensed x axis) and Octave 8's eig gives the largest |pole| of the loop closed with
// δ = −0.683 on K_D (±80 %) as 0.995177399906681. Unbalanced, Eigen's QR iteration gave 1.0118 (an unstable
// Monte Carlo trial inside μ's margin) and the rank-revealing solve a DC gain of 2.19.
TEST(Analysis, BadlyScaledIdentifiedLoopKeepsItsPolesAndDcGain) {
  const std::string dir = std::string(AMBSTUDIO_SOURCE_DIR) + "/tests/fixtures/lti/";
  const lti::StateSpace loop = io::read_model(dir + "self_sensing_closed_loop.json");
  EXPECT_NEAR(lti::dc_gain(loop)(0, 0), 1.0, 1e-9);
  const lti::StateSpace perturbed = io::read_model(dir + "badly_scaled_amb_loop.json");
  EXPECT_NEAR(lti::spectral_abscissa(perturbed), 0.995177399906681, 1e-9);
  EXPECT_TRUE(lti::is_stable(perturbed));
  // Its frequency response, and that of its balanced realization (a similarity), against Octave's freqresp
  // (5 digits printed): x/r1_x at 1 Hz 1.0059 + 0.043339i, at 50 Hz 1.6480 − 0.69575i; the cross-coupling
  // y/r1_x at 50 Hz −1.7187e-3 − 2.6620e-3i, which an unbalanced Hessenberg evaluation got as +2.10e-3 − 2.66e-3i.
  for (const lti::StateSpace& s : {loop, lti::balanced_realization(loop)}) {
    const auto f = lti::frequency_response(s, {1.0, 50.0});
    EXPECT_NEAR(f.values[0](0, 0).real(), 1.0059, 1e-4);
    EXPECT_NEAR(f.values[0](0, 0).imag(), 0.043339, 1e-5);
    EXPECT_NEAR(f.values[1](0, 0).real(), 1.6480, 1e-4);
    EXPECT_NEAR(f.values[1](0, 0).imag(), -0.69575, 1e-5);
    EXPECT_NEAR(f.values[1](1, 0).real(), -1.7187e-3, 1e-7);
    EXPECT_NEAR(f.values[1](1, 0).imag(), -2.6620e-3, 1e-7);
  }
}

TEST(Analysis, MimoTransmissionZerosSquareAndTall) {
  // diag((s+2)/(s+1), (s+5)/(s+4)) has zeros −2 and −5.
  const StateSpace g = append(siso({1, 2}, {1, 1}), siso({1, 5}, {1, 4}));
  const auto z = transmission_zeros(g);
  ASSERT_EQ(z.size(), 2u);
  EXPECT_NEAR(z[0].real(), -5, 1e-9);
  EXPECT_NEAR(z[1].real(), -2, 1e-9);
  // Tall: [1/(s+1); (s+3)/(s+1)] shares no zero between its rows: none.
  const StateSpace tall(M({{-1}}), M({{1}}), M({{1}, {2}}), M({{0}, {1}}));
  EXPECT_TRUE(transmission_zeros(tall).empty());
  // Tall with a common zero: [(s+2)/(s+1); 2(s+2)/(s+1)] → zero −2.
  const StateSpace tall2(M({{-1}}), M({{1}}), M({{1}, {2}}), M({{1}, {2}}));
  const auto z2 = transmission_zeros(tall2);
  ASSERT_EQ(z2.size(), 1u);
  EXPECT_NEAR(z2[0].real(), -2, 1e-8);
}

// Textbook resonance: |ω²/(s² + 2ζωs + ω²)| peaks at 1/(2ζ√(1−ζ²)) at ω√(1−2ζ²), down to ζ = 1e-4 and
// at resonances from 1e-3 to 1e4 rad/s (the level-set test must not depend on the frequency scale).
TEST(Norms, HinfOfSecondOrderMatchesClosedFormForLightDamping) {
  PeakGainOptions o;
  o.relative_tolerance = 1e-10;
  for (double w : {1e-3, 50.0, 1e4})
    for (double z : {0.05, 0.01, 1e-3, 1e-4}) {
      const auto r = hinf_norm(siso({w * w}, {1, 2 * z * w, w * w}), o);
      const double peak = 1.0 / (2 * z * std::sqrt(1 - z * z));
      EXPECT_LE(r.value, peak * (1 + 1e-12)) << "w " << w << " zeta " << z;
      EXPECT_GE(r.value, peak * (1 - 3e-10)) << "w " << w << " zeta " << z << ": " << r.method;
      EXPECT_GE(r.upper_bound, peak * (1 - 1e-12));
      EXPECT_NEAR(r.peak_frequency_hz * 2 * std::numbers::pi, w * std::sqrt(1 - 2 * z * z), 1e-3 * z * w);
    }
}

// Repeated poles: the square of the resonance above peaks at the square of its peak, same frequency.
TEST(Norms, HinfOfRepeatedResonanceIsSquareOfClosedForm) {
  const double w = 7, z = 0.01;
  const StateSpace g = siso({w * w}, {1, 2 * z * w, w * w});
  const auto r = hinf_norm(series(g, g));
  EXPECT_NEAR(r.value, std::pow(1.0 / (2 * z * std::sqrt(1 - z * z)), 2), 2e-9 * r.value);
}

// D ≠ 0: G = d + ω²/(s² + 2ζωs + ω²) with d = −0.5; |G(jν)|² is a rational function of ν, so its maximum
// is checked against a dense sweep of the closed-form value around the resonance (independent of the
// state-space evaluator).
TEST(Norms, HinfWithFeedthroughMatchesClosedFormSweep) {
  const double w = 3, z = 0.002, d = -0.5;
  const auto r = hinf_norm(siso({d, 2 * z * w * d, w * w * (1 + d)}, {1, 2 * z * w, w * w}));
  double sweep = 0;
  for (int k = 0; k <= 400000; ++k) {
    const double nu = w * (0.98 + 0.04 * k / 400000.0);
    sweep = std::max(sweep, std::abs(d + w * w / cd(w * w - nu * nu, 2 * z * w * nu)));
  }
  EXPECT_GE(r.value * (1 + 1e-9), sweep);
  EXPECT_LE(r.value, sweep * (1 + 1e-8));
}

// The reported failure: lightly damped modes (ζ 0.001–0.05) in a MIMO system, the level above the peak
// after one iteration. Reference: a sweep with a relative step of ζ/2000 around every mode.
TEST(Norms, HinfOfLightlyDampedMimoMatchesSweepAroundEveryMode) {
  std::mt19937 rng(21);
  std::normal_distribution<double> g;
  const std::vector<std::pair<double, double>> modes = {{2.22, 0.001}, {5.0, 0.003}, {13.0, 0.01}, {40.0, 0.05}};
  MatrixXd A = MatrixXd::Zero(8, 8);
  for (int i = 0; i < 4; ++i) {
    const auto [w, z] = modes[i];
    A.block(2 * i, 2 * i, 2, 2) << 0, 1, -w * w, -2 * z * w;
  }
  const MatrixXd T = MatrixXd::Identity(8, 8) + 0.3 * MatrixXd::NullaryExpr(8, 8, [&] { return g(rng); });
  const StateSpace s(T * A * T.inverse(), T * MatrixXd::NullaryExpr(8, 2, [&] { return g(rng); }),
                     MatrixXd::NullaryExpr(3, 8, [&] { return g(rng); }) * T.inverse(), MatrixXd::Zero(3, 2));
  PeakGainOptions o;
  o.relative_tolerance = 1e-10;
  const auto r = hinf_norm(s, o);
  double sweep = 0;
  for (const auto& [w, z] : modes) {
    const double f0 = w / (2 * std::numbers::pi);
    sweep = std::max(sweep, dense_peak(s, f0 * (1 - 5 * z), f0 * (1 + 5 * z), 20000));
  }
  EXPECT_GE(r.value * (1 + 2e-10), sweep) << r.method;
  EXPECT_LE(r.value, sweep * (1 + 1e-7));
}

// Discrete resonances near DC and near Nyquist, peak values from 1e-3 to 1e3 (the former absolute floor in
// the axis test failed for a peak near 1e-3): G(z) = g/((z − p)(z − p̄)), p = r·e^{jθ}. Reference: a sweep
// of the closed form |g/((e^{jφ} − p)(e^{jφ} − p̄))| around θ with a step of (1 − r)/2000.
TEST(Norms, DiscreteResonancesNearDcAndNyquistMatchClosedFormSweep) {
  for (double theta : {1e-3, 0.5, 3.1}) {
    for (double g : {1e-9, 1.0}) {
      const double r = 1 - 1e-3 * std::min(theta, 1.0), Ts = 1e-4;
      const cd p = std::polar(r, theta);
      const StateSpace d = siso({g}, {1, -2 * p.real(), std::norm(p)}, Ts);
      PeakGainOptions o;
      o.relative_tolerance = 1e-10;
      const auto res = hinf_norm(d, o);
      double sweep = 0, at = 0;
      const double span = 20 * (1 - r);
      for (int k = 0; k <= 40000; ++k) {
        const double phi = std::max(0.0, theta - span) + 2 * span * k / 40000.0;
        const cd e = std::polar(1.0, phi);
        const double v = std::abs(g / ((e - p) * (e - std::conj(p))));
        if (v > sweep) sweep = v, at = phi;
      }
      EXPECT_GE(res.value * (1 + 2e-10), sweep) << "theta " << theta << " g " << g << ": " << res.method;
      EXPECT_LE(res.value, sweep * (1 + 1e-6)) << "theta " << theta;
      EXPECT_NEAR(res.peak_frequency_hz * 2 * std::numbers::pi * Ts, at, 2 * span / 40000.0 + 1e-9);
    }
  }
}

// The Hamiltonian eigenvalues come from the square-reduced (Van Loan) route, whose small eigenvalues lose
// accuracy: the crossings |G(jν)| = L of ω²/(s² + 2ζωs + ω²) at half the peak, for ω from 1e-3 to 1e4, against
// the closed form ν² = ω²·(1 − 2ζ² ± √((1 − 2ζ²)² − 1 + 1/L²)).
TEST(Norms, LevelCrossingsOfLightlyDampedResonanceMatchClosedForm) {
  for (double w : {1e-3, 50.0, 1e4})
    for (double z : {1e-2, 1e-4}) {
      const double L = 0.5 / (2 * z * std::sqrt(1 - z * z)), a = 1 - 2 * z * z;
      const double root = std::sqrt(a * a - 1 + 1 / (L * L));
      const auto x = level_crossings(siso({w * w}, {1, 2 * z * w, w * w}), L);
      ASSERT_EQ(x.size(), 2u) << "w " << w << " zeta " << z;
      EXPECT_NEAR(x[0], w * std::sqrt(a - root), 1e-3 * z * w) << "w " << w << " zeta " << z;
      EXPECT_NEAR(x[1], w * std::sqrt(a + root), 1e-3 * z * w) << "w " << w << " zeta " << z;
    }
}

// The system of bench_lti (50 states, 4×4, seeded as there) at 1e-10: Octave's norm(sys, inf, 1e-10) gives
// 10.6558419471299 (engine/lti/README.md); a level just below the peak has crossings around it.
TEST(Norms, HinfOfSeeded50StateSystemMatchesOctave) {
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  MatrixXd A = MatrixXd::NullaryExpr(50, 50, [&] { return g(rng); });
  A -= (Eigen::EigenSolver<MatrixXd>(A).eigenvalues().real().maxCoeff() + 0.5) * MatrixXd::Identity(50, 50);
  // bench_lti draws B and C inside one call's arguments, evaluated right to left by GCC: C first.
  const MatrixXd C = MatrixXd::NullaryExpr(4, 50, [&] { return g(rng); });
  const MatrixXd B = MatrixXd::NullaryExpr(50, 4, [&] { return g(rng); });
  const StateSpace s(A, B, C, MatrixXd::Zero(4, 4));
  PeakGainOptions o;
  o.relative_tolerance = 1e-10;
  const auto r = hinf_norm(s, o);
  EXPECT_NEAR(r.value, 10.6558419471299, 2e-10 * 10.6558419471299) << r.method;
  EXPECT_GE(r.upper_bound, r.value);
  const auto x = level_crossings(s, 0.99 * r.value);
  const double w_peak = 2 * std::numbers::pi * r.peak_frequency_hz;
  ASSERT_GE(x.size(), 2u);
  EXPECT_TRUE(std::any_of(x.begin(), x.end(), [&](double w) { return w < w_peak; }));
  EXPECT_TRUE(std::any_of(x.begin(), x.end(), [&](double w) { return w > w_peak; }));
}

TEST(Norms, HinfMatchesDenseSweep) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const StateSpace s = random_stable(8, 3, 2, seed);
    const auto r = hinf_norm(s);
    const double sweep = dense_peak(s, 1e-4, 1e3, 20000);
    EXPECT_GE(r.value * (1 + 1e-9), sweep);
    EXPECT_LE(r.value, sweep * (1 + 1e-3));
  }
}

TEST(Norms, DiscreteHinfMatchesDenseSweepAndUnstableIsInfinite) {
  const StateSpace d = c2d(random_stable(6, 2, 2, 11), 0.05);
  const auto r = hinf_norm(d);
  const double sweep = dense_peak(d, 1e-4, 0.5 / 0.05 * 0.99999, 40000);
  EXPECT_GE(r.value * (1 + 1e-9), sweep);
  EXPECT_LE(r.value, sweep * (1 + 1e-3));
  EXPECT_TRUE(std::isinf(hinf_norm(siso({1}, {1, -1})).value));
  // L∞ of the unstable 1/(s − 1) is 1 at ω = 0.
  EXPECT_NEAR(peak_gain(siso({1}, {1, -1})).value, 1.0, 1e-9);
}

TEST(Norms, H2ClosedForms) {
  EXPECT_NEAR(h2_norm(siso({1}, {1, 3})), 1 / std::sqrt(6.0), 1e-12);  // 1/√(2a)
  const double a = 0.6, b = 2.0;
  EXPECT_NEAR(h2_norm(StateSpace(M({{a}}), M({{1}}), M({{b}}), M({{0}}), 0.1)), b / std::sqrt(1 - a * a), 1e-12);
  EXPECT_TRUE(std::isinf(h2_norm(siso({1, 1}, {1, 3}))));  // D ≠ 0 in continuous time
  // Second method: ‖G‖₂² = Σ ‖impulse response‖² for a discrete system.
  const StateSpace d = c2d(random_stable(5, 2, 2, 4), 0.1);
  MatrixXd u = MatrixXd::Zero(4000, 2);
  double energy = 0;
  for (int j = 0; j < 2; ++j) {
    u.setZero();
    u(0, j) = 1;
    energy += lsim(d, u).y.squaredNorm();
  }
  EXPECT_NEAR(h2_norm(d), std::sqrt(energy), 1e-9 * std::sqrt(energy));
}

TEST(Interconnect, FeedbackLftAndDiagramAgree) {
  const StateSpace G = siso({2}, {1, 1, -4});  // unstable plant
  const StateSpace K = siso({100, 200}, {1, 30});  // closed loop s³ + 31s² + 226s + 280: stable (Routh)
  const StateSpace T1 = feedback(series(K, G), StateSpace::gain(M({{1}})));
  // Generalized plant P = [G? ...]: closed loop via lower LFT with P = [[0 G]; [1 −G]] realized as a diagram.
  Diagram d;
  StateSpace g = G, k = K;
  g.set_input_names({"u"}), g.set_output_names({"y"});
  k.set_input_names({"e"}), k.set_output_names({"u"});
  d.add("G", g);
  d.add("K", k);
  d.add("sum", sum_block("+-"));
  d.expose_input("r", {"sum.in1"});
  d.connect("G.y", "sum.in2");
  d.connect("sum.out", "K.e");
  d.connect("K.u", "G.u");
  d.expose_output("y", "G.y");
  const StateSpace T2 = d.build();
  const auto f = logspace_hz(0.01, 100, 40);
  const auto a = frequency_response(T1, f), b = frequency_response(T2, f);
  for (size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(std::abs(a.values[i](0, 0) - b.values[i](0, 0)), 0, 1e-10);
  // Lower LFT of P = [0 G; I −G] (w = r, u; z = y, v = r − y) with K equals the same loop.
  StateSpace P(G.A(), M({{0, G.B()(0, 0)}, {0, G.B()(1, 0)}}), M({{G.C()(0, 0), G.C()(0, 1)}, {-G.C()(0, 0), -G.C()(0, 1)}}),
               M({{0, 0}, {1, 0}}));
  const auto c = frequency_response(lft_lower(P, K), f);
  for (size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(std::abs(a.values[i](0, 0) - c.values[i](0, 0)), 0, 1e-10);
  EXPECT_TRUE(is_stable(T1));
}

TEST(Interconnect, DiagramExposesInternalSignalsAndReportsWiringErrors) {
  Diagram d;
  StateSpace g = siso({1}, {1, 1});
  g.set_input_names({"u"}), g.set_output_names({"y"});
  d.add("G", g);
  EXPECT_THROW(d.add("G", g), InvalidInput);
  EXPECT_THROW(d.connect("G.u", "G.y"), InvalidInput);
  EXPECT_THROW(d.connect("H.y", "G.u"), InvalidInput);
  EXPECT_THROW(d.build(), InvalidInput);  // G.u unconnected
  d.expose_input("w", {"G.u"});
  d.expose_output("y", "G.y");
  Diagram::BuildOptions o;
  o.expose_internal_signals = true;
  const StateSpace s = d.build(o);
  ASSERT_EQ(s.num_outputs(), 3);
  EXPECT_EQ(s.outputs()[2].name, "G.u");
  MatrixXd u = MatrixXd::Ones(10, 1);
  const auto r = lsim(s, u, {.dt = 0.1});
  EXPECT_NEAR(r.y(5, 2), 1.0, 1e-15);  // the input signal itself
}

TEST(Interconnect, SingularAlgebraicLoopIsReported) {
  // Positive feedback of a unit gain around a unit gain: (I − D E) = 0.
  EXPECT_THROW(feedback(StateSpace::gain(M({{1}})), StateSpace::gain(M({{1}})), +1), NumericalFailure);
  // A non-singular algebraic loop is solved: 2/(1 + 2·3) = 2/7.
  EXPECT_NEAR(feedback(StateSpace::gain(M({{2}})), StateSpace::gain(M({{3}}))).D()(0, 0), 2.0 / 7.0, 1e-15);
}

TEST(Simulate, ContinuousZohAndFohAreExact) {
  const StateSpace s = siso({1}, {1, 1});
  const double dt = 0.01;
  const int N = 500;
  MatrixXd step = MatrixXd::Ones(N, 1), ramp(N, 1);
  for (int k = 0; k < N; ++k) ramp(k, 0) = k * dt;
  const auto a = lsim(s, step, {.dt = dt});
  SimulationOptions foh{.dt = dt, .hold = InputHold::FirstOrderHold};
  const auto b = lsim(s, ramp, foh);
  for (int k = 0; k < N; k += 37) {
    const double t = k * dt;
    EXPECT_NEAR(a.y(k, 0), 1 - std::exp(-t), 1e-13);
    EXPECT_NEAR(b.y(k, 0), t - 1 + std::exp(-t), 1e-13);
  }
}

TEST(Simulate, DiscreteWithInitialStateAndBadInput) {
  const StateSpace d(M({{0.5}}), M({{1}}), M({{1}}), M({{0}}), 1.0);
  SimulationOptions o;
  o.x0 = Eigen::VectorXd::Constant(1, 8.0);
  const auto r = lsim(d, MatrixXd::Zero(5, 1), o);
  EXPECT_DOUBLE_EQ(r.y(4, 0), 0.5);  // 8 · 0.5⁴
  EXPECT_THROW(lsim(d, MatrixXd::Zero(5, 2)), InvalidInput);
  MatrixXd bad = MatrixXd::Zero(5, 1);
  bad(2, 0) = std::nan("");
  EXPECT_THROW(lsim(d, bad), InvalidInput);
  EXPECT_THROW(lsim(siso({1}, {1, 1}), MatrixXd::Zero(5, 1)), InvalidInput);  // continuous needs dt
}

TEST(TransferFunction, WellConditionedAndIllConditionedConversions) {
  const auto good = to_zero_pole_gain(siso({3, 6}, {1, 4, 3}));
  EXPECT_TRUE(good.quality.warning.empty()) << good.quality.warning;
  EXPECT_NEAR(good.value.gain, 3.0, 1e-10);
  EXPECT_LT(good.quality.max_relative_error, 1e-9);
  // A 16th-order chain of lightly damped modes sampled at 1 MHz: poles cluster at z = 1 (section 3.5) and
  // the polynomial form loses the response — the case section 3.7.2 warns about.
  StateSpace chain = siso({1}, {1, 2 * 0.02 * 300, 300 * 300});
  for (int k = 1; k < 8; ++k) chain = series(chain, siso({1}, {1, 2 * 0.02 * (300 + 40.0 * k), std::pow(300 + 40.0 * k, 2)}));
  const auto bad = to_transfer_function(c2d(chain, 1e-6));
  EXPECT_FALSE(bad.quality.warning.empty());
}

// Reference: the zero-pole-gain product itself, k·Π(jω − zᵢ)/Π(jω − pᵢ), evaluated directly.
TEST(TransferFunction, SectionCascadeOfZeroPoleGainReproducesItsResponse) {
  const auto error_of = [](const ZeroPoleGain& zpk, const StateSpace& sys) {
    const TransferMatrixEvaluator eval(sys);
    double worst = 0;
    for (double f : logspace_hz(1e-2, 1e5, 200)) {
      const cd expected = zpk(cd(0, 2 * std::numbers::pi * f));
      worst = std::max(worst, std::abs(eval.at_frequency(f)(0, 0) - expected) / std::abs(expected));
    }
    return worst;
  };
  const auto matches = [&](const ZeroPoleGain& zpk) {
    const StateSpace sys = to_state_space(zpk);
    EXPECT_EQ(sys.num_states(), static_cast<int>(zpk.poles.size()));
    return error_of(zpk, sys);
  };
  // Mixed: a complex zero pair against real poles, a real zero against a complex pole pair, odd counts.
  EXPECT_LT(matches({{cd(-3, 40), cd(-3, -40), -7.0}, {-1.0, -20.0, cd(-5, 300), cd(-5, -300), -900.0}, 2.5}), 1e-10);
  EXPECT_LT(matches({{-2.0, -50.0}, {-10.0, -10.0}, 4.0}), 1e-10);  // biproper, repeated pole
  EXPECT_LT(matches({{}, {}, -3.0}), 1e-14);                        // a gain
  // 40 real poles and 30 real zeros spread over six decades, as the thesis fitter of section 4.4.3 gives:
  // the expanded polynomials lose the response (section 3.7.2; 1e-2 relative before the evaluator balanced its
  // realization, 4.5e-5 after); the cascade keeps it two orders of magnitude better.
  ZeroPoleGain many{{}, {}, 1.0};
  for (int k = 0; k < 40; ++k) many.poles.push_back(-std::pow(10.0, -1.0 + 6.0 * k / 39));
  for (int k = 0; k < 30; ++k) many.zeros.push_back(-1.1 * std::pow(10.0, -1.0 + 6.0 * k / 39));
  const double cascade = matches(many);
  EXPECT_LT(cascade, 1e-7);
  EXPECT_GT(error_of(many, to_state_space(TransferFunction{poly_from_roots(many.zeros), poly_from_roots(many.poles)})), 100 * cascade);

  EXPECT_THROW(to_state_space(ZeroPoleGain{{-1.0, -2.0}, {-3.0}, 1.0}), InvalidInput);      // improper
  EXPECT_THROW(to_state_space(ZeroPoleGain{{}, {cd(-1, 2)}, 1.0}), InvalidInput);           // no conjugate
  EXPECT_THROW(to_state_space(ZeroPoleGain{{}, {-1.0}, 1.0, 0.01}), InvalidInput);          // discrete
}

TEST(FrequencyResponse, HessenbergEvaluationMatchesDirectSolve) {
  const StateSpace s = random_stable(30, 4, 3, 5);
  TransferMatrixEvaluator G(s);
  for (double f : {0.0, 0.01, 1.0, 37.0}) {
    const cd jw(0, 2 * std::numbers::pi * f);
    const Eigen::MatrixXcd direct =
        s.C() * (jw * Eigen::MatrixXcd::Identity(30, 30) - s.A().cast<cd>()).partialPivLu().solve(s.B().cast<cd>()) + s.D();
    EXPECT_LT((G.at_frequency(f) - direct).norm(), 1e-11 * direct.norm());
  }
  EXPECT_THROW(frequency_response(s, {-1.0}), InvalidInput);
}

// Appendix C, figure C.4: at K = 1 the gain margin is the Jury limit (1 − 0.368)/0.264 ≈ 2.39, at the
// oscillation frequency of the limit (≈ 1.32 rad/s).
TEST(AppendixC, GainMarginEqualsTheJuryLimit) {
  const auto m = margins(appendix_c_plant());
  EXPECT_TRUE(m.closed_loop_stable);
  EXPECT_NEAR(m.gain_margin, (1.0 - 0.368) / 0.264, 1e-9);
  EXPECT_NEAR(2 * std::numbers::pi * m.phase_crossover_hz, 1.32, 0.01);
  EXPECT_GT(m.phase_margin_deg, 0.0);
  // Second method for the phase margin: |L| = 1 and the angle at that frequency, by direct evaluation.
  const cd L = TransferMatrixEvaluator(appendix_c_plant()).at_frequency(m.gain_crossover_hz)(0, 0);
  EXPECT_NEAR(std::abs(L), 1.0, 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, 180 + std::arg(L) * 180 / std::numbers::pi, 1e-9);
}

// MATLAB's allmargin documentation example: L = 25/(s³ + 10s² + 10s + 10) has GainMargin 3.6000 at
// 3.1623 rad/s and PhaseMargin 29.1104° at 1.7844 rad/s, closed loop stable. Closed form: the phase
// crossover is ω² = 10 (Im of the denominator vanishes) where the denominator is 10 − 10ω² = −90.
TEST(Margins, MatlabAllmarginExample) {
  const auto all = all_margins(siso({25}, {1, 10, 10, 10}));
  ASSERT_EQ(all.gain_margins.size(), 1u);
  EXPECT_NEAR(all.gain_margins[0].gain_margin, 90.0 / 25.0, 1e-10);
  EXPECT_NEAR(all.gain_margins[0].frequency_hz * 2 * std::numbers::pi, std::sqrt(10.0), 1e-10);
  ASSERT_EQ(all.phase_margins.size(), 1u);
  EXPECT_NEAR(all.phase_margins[0].phase_margin_deg, 29.1104, 5e-5);
  EXPECT_NEAR(all.phase_margins[0].frequency_hz * 2 * std::numbers::pi, 1.7844, 5e-5);
  EXPECT_TRUE(all.closed_loop_stable);
}

// A conditionally stable loop L = 20 (s + 1)²/(s³ (s/20 + 1)²) has two phase crossovers, where
// atan ω − atan(ω/20) = 45°, i.e. ω² − 19ω + 20 = 0: ω = (19 ∓ √281)/2, with k = 1/|L(jω)| ≈ 0.0312 and
// ≈ 1.604. MATLAB's margin reports the one closest to 0 dB (1.604), not the smallest k.
TEST(Margins, GainMarginIsTheOneClosestToZeroDbAsInMatlab) {
  const StateSpace L = series(siso({20, 40, 20}, {1, 0, 0, 0}), siso({400}, {1, 40, 400}));
  auto mag = [](double w) { return 20 * (1 + w * w) / (w * w * w * (1 + w * w / 400)); };
  const double w1 = (19 - std::sqrt(281.0)) / 2, w2 = (19 + std::sqrt(281.0)) / 2;
  const auto all = all_margins(L);
  ASSERT_EQ(all.gain_margins.size(), 2u);
  EXPECT_NEAR(all.gain_margins[0].frequency_hz * 2 * std::numbers::pi, w1, 1e-9 * w1);
  EXPECT_NEAR(all.gain_margins[0].gain_margin, 1 / mag(w1), 1e-9 / mag(w1));
  EXPECT_NEAR(all.gain_margins[1].frequency_hz * 2 * std::numbers::pi, w2, 1e-9 * w2);
  EXPECT_NEAR(all.gain_margins[1].gain_margin, 1 / mag(w2), 1e-9 / mag(w2));
  const auto m = margins(L);
  EXPECT_NEAR(m.gain_margin, 1 / mag(w2), 1e-9 / mag(w2));
  EXPECT_NEAR(m.phase_crossover_hz, all.gain_margins[1].frequency_hz, 0.0);
  // Gains between the two crossovers keep the loop stable, so k = 1 does.
  EXPECT_TRUE(m.closed_loop_stable);
}

// Narrow crossover band: L = (18.8 + 0.33·M(s))/s with M a ζ = 0.0015 mode at 98 rad/s has |L| > 1 only
// below ≈ 18.8 rad/s and between ≈ 97.878 and 98.055 rad/s, strictly between two points (97.606, 98.057)
// of the former 4000-point grid, which therefore reported only the ≈ 90° margin at 18.8 rad/s. Reference:
// the closed-form L(jω), a sweep with step 1e-4 rad/s to bracket |L| = 1, and bisection.
TEST(Margins, NarrowCrossoverBandIsFound) {
  const double z = 0.0015, w = 98, k2 = 0.33;
  const StateSpace L = series(parallel(StateSpace::gain(M({{18.8}})), siso({k2 * w * w}, {1, 2 * z * w, w * w})), siso({1}, {1, 0}));
  auto Ljw = [&](double x) { return (18.8 + k2 * w * w / cd(w * w - x * x, 2 * z * w * x)) / cd(0, x); };
  auto f = [&](double x) { return std::abs(Ljw(x)) - 1; };
  std::vector<double> cross;
  for (double x = 97.0; x < 99.0; x += 1e-4)
    if ((f(x) < 0) != (f(x + 1e-4) < 0)) {
      double a = x, b = x + 1e-4;
      for (int i = 0; i < 60; ++i) ((f(0.5 * (a + b)) < 0) == (f(a) < 0) ? a : b) = 0.5 * (a + b);
      cross.push_back(0.5 * (a + b));
    }
  ASSERT_EQ(cross.size(), 2u);
  // The band lies between two consecutive points of the old grid logspace(1e-4 Hz, 1e4 Hz, 4000).
  const auto grid = logspace_hz(1e-4, 1e4, 4000);
  const auto above = std::upper_bound(grid.begin(), grid.end(), cross[0] / (2 * std::numbers::pi));
  EXPECT_GT(*above * 2 * std::numbers::pi, cross[1]);
  const auto all = all_margins(L);
  ASSERT_EQ(all.phase_margins.size(), 3u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(all.phase_margins[1 + i].frequency_hz * 2 * std::numbers::pi, cross[i], 1e-9 * w);
    EXPECT_NEAR(all.phase_margins[1 + i].phase_margin_deg, 180 + std::arg(Ljw(cross[i])) * 180 / std::numbers::pi - (i ? 360 : 0), 1e-6);
  }
  const auto m = margins(L);
  EXPECT_NEAR(m.phase_margin_deg, 180 + std::arg(Ljw(cross[1])) * 180 / std::numbers::pi - 360, 1e-6);
  EXPECT_LT(m.phase_margin_deg, -9.0);  // ≈ −10.08°: the loop is nearly unstable at the resonance
  EXPECT_NEAR(m.gain_crossover_hz * 2 * std::numbers::pi, cross[1], 1e-9 * w);
}

// Discrete loops, crossings on the unit circle. L = 0.4/(z² − 0.5 z): Im L = 0 where sin θ (2 cos θ − 0.5) = 0;
// at cos θ = 1/4 the denominator is −1, so k = 2.5; at θ = π, L(−1) = +0.4/1.5 is not a phase crossover and
// must not be reported; |L| = 0.4/|e^{jθ} − 0.5| ≤ 0.8, so there is no gain crossover. L = 0.25/(z + 0.5): L(−1) = −0.5, so the Nyquist frequency is a genuine crossover with
// k = 2 (the closed-loop pole −0.5 − 0.25 k reaches z = −1 at k = 2).
TEST(Margins, DiscreteCrossingsOnTheUnitCircleAndAtNyquist) {
  const double Ts = 0.01;
  const auto a = all_margins(siso({0.4}, {1, -0.5, 0}, Ts));
  ASSERT_EQ(a.gain_margins.size(), 1u);
  EXPECT_NEAR(a.gain_margins[0].gain_margin, 2.5, 1e-10);
  EXPECT_NEAR(a.gain_margins[0].frequency_hz * 2 * std::numbers::pi * Ts, std::acos(0.25), 1e-10);
  EXPECT_TRUE(a.phase_margins.empty());
  const auto b = all_margins(siso({0.25}, {1, 0.5}, Ts));
  ASSERT_EQ(b.gain_margins.size(), 1u);
  EXPECT_NEAR(b.gain_margins[0].gain_margin, 2.0, 1e-12);
  EXPECT_NEAR(b.gain_margins[0].frequency_hz, 0.5 / Ts, 1e-9);
  EXPECT_TRUE(b.closed_loop_stable);
}
