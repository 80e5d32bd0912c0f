// "Is this data LTI?" (engine/ident/data_diagnosis.hpp, reference section 3.1). Each test names its
// independent reference: a system LTI by construction, the exact stationary density of a white-noise-driven
// Duffing oscillator, closed-form variances of a first-order filter, and hand-computed measures.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "invalid_input.hpp"
#include "ident/data_diagnosis.hpp"
#include "lti/conversions.hpp"

namespace ambstudio::ident {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::invalid_input_message;

VectorXd white(Index n, std::uint64_t seed, double sd = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sd);
  VectorXd v(n);
  for (Index k = 0; k < n; ++k) v(k) = g(rng);
  return v;
}

IdentificationData siso(const VectorXd& u, const VectorXd& y, double Ts) {
  return {MatrixXd(u), MatrixXd(y), Ts, {"u"}, {"y"}};
}

// y[k+1] = a y[k] + b u[k]: σ_y²/σ_u² = b²/(1 − a²) for white u (closed form of a first-order AR filter).
VectorXd first_order(const VectorXd& u, double a, double b) {
  VectorXd y(u.size());
  double s = 0;
  for (Index k = 0; k < u.size(); ++k) {
    y(k) = s;
    s = a * s + b * u(k);
  }
  return y;
}

lti::StateSpace first_order_model(double a, double b, double Ts) {
  return lti::StateSpace(MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, b), MatrixXd::Ones(1, 1),
                         MatrixXd::Zero(1, 1), Ts);
}

// Reference: an LTI system by construction (a discrete 2×2 system with white inputs, white measurement noise
// 5 % of the outputs' s.d.), white noise being stationary by definition (section 3.1.2). The run test has a
// 5 % false-rejection rate per moment, so any seed passes with probability ≈ 0.9; this one is fixed.
TEST(DataDiagnosis, WhiteNoiseDrivenLtiDataAreStationaryAndLinear) {
  const Index n = 60000;  // 1000 samples per segment, the reference's minimum for consistent moments
  const double Ts = 1e-3;
  MatrixXd A(2, 2), B(2, 2), C(2, 2);
  A << 0.9, 0.2, -0.2, 0.9;
  B << 1, 0, 0.5, 1;
  C << 1, 0, 0.3, 1;
  const lti::StateSpace sys(A, B, C, MatrixXd::Zero(2, 2), Ts);
  MatrixXd u(n, 2);
  u << white(n, 11), white(n, 12);
  MatrixXd y(n, 2);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  for (Index k = 0; k < n; ++k) {
    y.row(k) = (C * x).transpose();
    x = A * x + B * u.row(k).transpose();
  }
  const VectorXd sd = ((y.rowwise() - y.colwise().mean()).colwise().squaredNorm() / double(n)).cwiseSqrt();
  y.col(0) += white(n, 13, 0.05 * sd(0));
  y.col(1) += white(n, 14, 0.05 * sd(1));
  const IdentificationData data{u, y, Ts, {"u1", "u2"}, {"y1", "y2"}};

  const DataDiagnosis given = diagnose(data, sys);
  EXPECT_TRUE(given.stationary);
  EXPECT_TRUE(given.gain_steady);
  EXPECT_TRUE(given.linear);
  EXPECT_EQ(given.signals.size(), 4u);
  EXPECT_EQ(given.gains.size(), 4u);
  EXPECT_EQ(given.window, 1000);
  // R² = 1/(1 + 0.05²) for exact dynamics and 5 % noise; γ = √(1 + 0.05²).
  EXPECT_NEAR(given.linearity.r2_all, 1 / 1.0025, 2e-3);
  for (Index i = 0; i < 2; ++i) EXPECT_NEAR(given.linearity.gain_measure(i), std::sqrt(1.0025), 5e-3);

  const DataDiagnosis fitted = diagnose(data, std::nullopt);
  EXPECT_EQ(fitted.linearity.source, ModelSource::Fitted);
  EXPECT_EQ(fitted.linearity.evaluated.begin, n / 2);
  EXPECT_TRUE(fitted.linear);
  EXPECT_GT(fitted.linearity.r2_all, 0.99);

  // The JSON report reads back to the same verdicts and numbers (what `figure diagnose` draws).
  const DataDiagnosis back = diagnosis_from_json(diagnosis_to_json(given), "report");
  EXPECT_EQ(back.stationary, given.stationary);
  EXPECT_EQ(back.linear, given.linear);
  EXPECT_EQ(back.gains[3].gain, given.gains[3].gain);
  EXPECT_EQ(back.signals[2].test.tests[1].count.runs, given.signals[2].test.tests[1].count.runs);
  EXPECT_DOUBLE_EQ(back.linearity.r2_all, given.linearity.r2_all);
}

// x'' + c x' + k x + k3 x³ = F, F held over each sample (white, s.d. sigma_f): RK4 with 4 steps per sample.
VectorXd duffing(const VectorXd& f, double Ts, double c, double k, double k3) {
  VectorXd x(f.size());
  double p = 0, v = 0;
  const double h = Ts / 4;
  auto acc = [&](double pp, double vv, double ff) { return ff - c * vv - k * pp - k3 * pp * pp * pp; };
  for (Index s = 0; s < f.size(); ++s) {
    x(s) = p;
    for (int j = 0; j < 4; ++j) {
      const double k1p = v, k1v = acc(p, v, f(s));
      const double k2p = v + h / 2 * k1v, k2v = acc(p + h / 2 * k1p, v + h / 2 * k1v, f(s));
      const double k3p = v + h / 2 * k2v, k3v = acc(p + h / 2 * k2p, v + h / 2 * k2v, f(s));
      const double k4p = v + h * k3v, k4v = acc(p + h * k3p, v + h * k3v, f(s));
      p += h / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  return x;
}

// E[x²] under the exact stationary density of the white-noise-driven Duffing oscillator (Caughey 1963; the
// Fokker–Planck equation's solution): p(x) ∝ exp(−(2c/q)(k x²/2 + k3 x⁴/4)), q the force's intensity.
double duffing_mean_square(double c, double k, double k3, double q) {
  const double beta = 2 * c / q, xmax = 8 / std::sqrt(beta * k);
  double num = 0, den = 0;
  const int steps = 20000;
  for (int i = -steps; i <= steps; ++i) {
    const double x = xmax * i / steps, w = std::exp(-beta * (k * x * x / 2 + k3 * x * x * x * x / 4));
    num += x * x * w, den += w;
  }
  return num / den;
}

// Reference: the exact stationary density above. The model is the oscillator's linear part (k3 = 0), the
// LTI model one would fit at small amplitude; (3.8) γ = σ{y}/σ{ŷ} should then be √(E_nl[x²]/E_lin[x²]).
// Driven softly (k3 x² ≈ 10⁻⁴ k) γ ≈ 1; driven hard (3 k3 σ_lin² = k) the hardening spring lowers the gain
// to ≈ 0.78 and the gain measure flags it.
TEST(DataDiagnosis, GainMeasureFlagsAHardDrivenDuffingOscillatorOnly) {
  const double Ts = 1e-3, w0 = 2 * M_PI * 5, k = w0 * w0, c = 2 * 0.1 * w0;
  const Index n = 120000;
  const double sigma_f = 100, q = sigma_f * sigma_f * Ts;  // ZOH white force ≈ white noise of intensity σ²Ts
  const double lin_ms = q / (2 * c * k);                    // σ_x² of the linear oscillator
  const double k3 = k / (3 * lin_ms);
  const lti::StateSpace linear_part((MatrixXd(2, 2) << 0, 1, -k, -c).finished(), (MatrixXd(2, 1) << 0, 1).finished(),
                                    (MatrixXd(1, 2) << 1, 0).finished(), MatrixXd::Zero(1, 1));  // continuous
  const VectorXd f = white(n, 21, sigma_f);

  const DataDiagnosis hard = diagnose(siso(f, duffing(f, Ts, c, k, k3), Ts), linear_part);
  const double expected = std::sqrt(duffing_mean_square(c, k, k3, q) / duffing_mean_square(c, k, 0, q));
  EXPECT_NEAR(expected, 0.786, 0.02);  // statistical linearisation's golden-ratio estimate, as a sanity check
  EXPECT_NEAR(hard.linearity.gain_measure(0), expected, 0.05 * expected);
  EXPECT_FALSE(hard.linear);

  const VectorXd soft_f = 0.01 * f;
  const DataDiagnosis soft = diagnose(siso(soft_f, duffing(soft_f, Ts, c, k, k3), Ts), linear_part);
  EXPECT_NEAR(soft.linearity.gain_measure(0), 1.0, 1e-3);
  EXPECT_GT(soft.linearity.r2_all, 0.999);
  EXPECT_TRUE(soft.linear);
}

// Reference: closed form of the first-order filter, σ_y/σ_u = b/√(1 − a²), and the gain stepping by 1.5 at
// the middle of the record. The windowed gain sits at that value before and 1.5 times it after, its sequence
// has far too few runs (2) for its 60 values, and so has the output's variance; the record is neither
// stationary (time-invariant) nor linear for the first half's model (R²/γ over the whole record).
TEST(DataDiagnosis, GainStepMidRecordIsFlaggedByTheWindowedGainAndTheRunTest) {
  const Index n = 60000;
  const double Ts = 1e-3, a = 0.8, b = 0.5, g0 = b / std::sqrt(1 - a * a);
  const VectorXd u = white(n, 31);
  VectorXd y = first_order(u, a, b);
  y.tail(n / 2) *= 1.5;
  const DataDiagnosis d = diagnose(siso(u, y, Ts), first_order_model(a, b, Ts));
  ASSERT_EQ(d.gains.size(), 1u);
  const GainTrack& t = d.gains[0];
  ASSERT_EQ(t.gain.size(), 60);
  EXPECT_NEAR(t.gain.head(30).mean(), g0, 0.02 * g0);
  EXPECT_NEAR(t.gain.tail(30).mean(), 1.5 * g0, 0.02 * 1.5 * g0);
  EXPECT_EQ(t.count.runs, 2);
  EXPECT_FALSE(t.steady);
  EXPECT_FALSE(d.gain_steady);
  EXPECT_EQ(d.signals[0].test.verdict, stats::StationarityVerdict::Stationary);  // the input is white noise
  // The output's variance sequence has 2 runs, but its mean, skewness and kurtosis pass (the mixture's kurtosis
  // 3.44 leaves 3 of 60 segments above, and 7 runs is the most 3 + 57 values can have): the majority vote on
  // the signals alone accepts this record, which is why the verdict also needs a steady gain.
  EXPECT_FALSE(d.signals[1].test.tests[1].stationary);
  EXPECT_EQ(d.signals[1].test.tests[1].count.runs, 2);
  EXPECT_TRUE(d.signals_stationary);
  EXPECT_FALSE(d.stationary);
  EXPECT_FALSE(d.linear);
  // Same system without the step: every verdict accepts.
  const DataDiagnosis steady = diagnose(siso(u, first_order(u, a, b), Ts), first_order_model(a, b, Ts));
  EXPECT_TRUE(steady.gain_steady);
  EXPECT_TRUE(steady.stationary);
  EXPECT_TRUE(steady.linear);
}

// Hand-computed: u = ±1, ±3 repeating (mean exactly 0, variance 5·n/(n − 1)). y = 3u on the first 10 windows
// and y = u on the last 10: windowed gains exactly 3 and 1, the whole record's gain √((9 + 1)/2) = √5, two
// runs, 10 above and 10 below; P(R = 2) = 2/C(20, 10) ≈ 1.1·10⁻⁵, far outside the interval. A static model
// y = u (no states) then has γ = √5 and R² = 1 − Σ(y − u)²/Σy² = 1 − (4·10)/(9·10 + 10) = 0.6.
TEST(DataDiagnosis, MeasuresMatchHandComputedValues) {
  const Index window = 40, n = 20 * window;
  VectorXd u(n), y(n);
  const double pattern[4] = {1, -1, 3, -3};
  for (Index k = 0; k < n; ++k) u(k) = pattern[k % 4];
  y << 3 * u.head(n / 2), u.tail(n / 2);
  DiagnosisOptions o;
  o.window = window;
  o.run_test.segments = 20;
  const DataDiagnosis d = diagnose(siso(u, y, 0.01), lti::StateSpace::gain(MatrixXd::Ones(1, 1), 0.01), o);
  const GainTrack& t = d.gains[0];
  ASSERT_EQ(t.gain.size(), 20);
  for (Index k = 0; k < 20; ++k) EXPECT_NEAR(t.gain(k), k < 10 ? 3.0 : 1.0, 1e-12);
  EXPECT_NEAR(t.whole_record, std::sqrt(5.0), 1e-12);
  EXPECT_EQ(t.count.runs, 2);
  EXPECT_EQ(t.count.above, 10);
  EXPECT_EQ(t.count.below, 10);
  EXPECT_GT(t.interval.lower, 2);
  EXPECT_FALSE(t.steady);
  EXPECT_NEAR(d.linearity.gain_measure(0), std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(d.linearity.r2_all, 0.6, 1e-12);
  EXPECT_FALSE(d.linear);
  // The input's segment means all equal the record's (0) and its segment variances (n − 1 = 39) all lie
  // above the record's (n − 1 = 799): no run on either side, so both tests reject.
  EXPECT_FALSE(d.signals[0].test.tests[0].stationary);
  EXPECT_FALSE(d.signals[0].test.tests[1].stationary);
  // y = 2u against the model y = 2u: R² = 1, γ = 1 exactly; linear.
  const DataDiagnosis exact = diagnose(siso(u, 2 * u, 0.01), lti::StateSpace::gain(MatrixXd::Constant(1, 1, 2), 0.01), o);
  EXPECT_NEAR(exact.linearity.r2_all, 1.0, 1e-12);
  EXPECT_NEAR(exact.linearity.gain_measure(0), 1.0, 1e-12);
  EXPECT_TRUE(exact.linear);
}

TEST(DataDiagnosis, BadDataAreRefusedNamingTheSignalSampleOrOption) {
  const Index n = 1200;
  const VectorXd u = white(n, 41), y = first_order(u, 0.5, 1.0);
  const lti::StateSpace m = first_order_model(0.5, 1.0, 1e-3);
  VectorXd bad = y;
  bad(123) = std::nan("");
  EXPECT_NE(invalid_input_message([&] { diagnose(siso(u, bad, 1e-3), m); }).find("output 'y': sample 123 is NaN"),
            std::string::npos);
  EXPECT_NE(invalid_input_message([&] { diagnose(siso(u, VectorXd::Constant(n, 2.0), 1e-3), m); }).find("output 'y': is constant"),
            std::string::npos);
  EXPECT_NE(invalid_input_message([&] { diagnose(siso(u.head(400), y.head(400), 1e-3), m); }).find("segments: 400 samples"),
            std::string::npos);
  DiagnosisOptions o;
  o.window = 400;
  EXPECT_NE(invalid_input_message([&] { diagnose(siso(u, y, 1e-3), m, o); }).find("window: 1200 samples hold 3 windows"),
            std::string::npos);
  EXPECT_NE(invalid_input_message([&] { diagnose(siso(u, y, 1e-3), first_order_model(0.5, 1.0, 2e-3)); }).find("model: is sampled"),
            std::string::npos);
  EXPECT_NE(invalid_input_message([&] { diagnose(siso(u, y, 1e-3), lti::StateSpace::gain(MatrixXd::Ones(2, 1), 1e-3)); })
                .find("model: has 1 inputs and 2 outputs"),
            std::string::npos);
  VectorXd steps = u;
  steps.head(300).setConstant(1.0);  // constant over the first windows of 20 samples
  EXPECT_NE(invalid_input_message([&] { diagnose(siso(steps, y, 1e-3), m); }).find("input 'u': is constant over samples 0:20"),
            std::string::npos);
  o.window = 0;
  o.gain_tolerance = 0;
  EXPECT_NE(invalid_input_message([&] { diagnose(siso(u, y, 1e-3), m, o); }).find("gain_tolerance"), std::string::npos);
  // An unstable model's simulation diverges: R² and γ are not measured (section 3.1.3: R² is for stable
  // models), the run test and the windowed gain still are.
  const DataDiagnosis unstable = diagnose(siso(u, y, 1e-3), first_order_model(1.5, 1.0, 1e-3));
  EXPECT_FALSE(unstable.linearity.measured);
  EXPECT_NE(unstable.linearity.reason.find("unstable"), std::string::npos);
  EXPECT_FALSE(unstable.linear);
  EXPECT_TRUE(diagnosis_to_json(unstable)["linear"].is_null());
  EXPECT_EQ(unstable.gains.size(), 1u);
}

TEST(DataDiagnosis, CancellationStopsTheRun) {
  const Index n = 6000;
  const VectorXd u = white(n, 51);
  DiagnosisOptions o;
  o.cancel.cancel();
  EXPECT_THROW(diagnose(siso(u, first_order(u, 0.5, 1.0), 1e-3), std::nullopt, o), Cancelled);
}

}  // namespace
}  // namespace ambstudio::ident
