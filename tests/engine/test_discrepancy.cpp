// The residual-to-effect workflow (engine/discrepancy, issue 12) on data with an effect the model lacks.
// References: every synthetic record is generated here, by lti::lsim of a known linear system (or a
// Runge–Kutta integration of a known nonlinear ODE) with the effect applied by hand, so the true effect and
// its parameter are known in closed form; Silverbox is real measured data whose README gives the published
// linear (≈14 mV) and linear-plus-cubic (≈1.8 mV) errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "core/errors.hpp"
#include "discrepancy/discrepancy_analysis.hpp"
#include "io/time_series.hpp"
#include "lti/conversions.hpp"
#include "lti/simulate.hpp"

namespace ambstudio::discrepancy {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kTs = 0.01;  // 100 Hz
constexpr Index kN = 20000;

/// A mass–spring–damper force → position, 5 Hz, ζ = 0.1, unit static gain (continuous).
lti::StateSpace msd(double omega = 2 * M_PI * 5, double zeta = 0.1) {
  Eigen::Matrix2d A;
  A << 0, 1, -omega * omega, -2 * zeta * omega;
  lti::StateSpace g(A, Eigen::Vector2d(0, omega * omega), Eigen::RowVector2d(1, 0), Eigen::MatrixXd::Zero(1, 1));
  g.set_input_names({"u"});
  g.set_output_names({"y"});
  return g;
}

/// Band-limited noise: white Gaussian through a 2nd-order Butterworth-like low-pass at 15 Hz (unit s.d.).
VectorXd band_limited_noise(Index N, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  VectorXd w(N);
  for (Index k = 0; k < N; ++k) w[k] = n(rng);
  const lti::StateSpace lp = lti::c2d(msd(2 * M_PI * 15, 0.7), kTs);
  VectorXd u = lti::lsim(lp, w).y.col(0);
  return u / std::sqrt((u.array() - u.mean()).square().mean());
}

VectorXd white(Index N, double sd, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sd);
  VectorXd w(N);
  for (Index k = 0; k < N; ++k) w[k] = n(rng);
  return w;
}

ident::IdentificationData record(const VectorXd& u, const VectorXd& y) {
  return ident::IdentificationData{u, y, kTs, {"u"}, {"y"}};
}

const ident::DataSplit kHalves{{0, kN / 2}, {kN / 2, kN}};

VectorXd linear_response(const VectorXd& u) { return lti::lsim(lti::c2d(msd(), kTs), u).y.col(0); }

double sd(const VectorXd& x) { return std::sqrt((x.array() - x.mean()).square().mean()); }

DiscrepancyResult run(const ident::IdentificationData& d, bool given, int order = 0) {
  DiscrepancyOptions o;
  o.order = order;
  return analyse_discrepancy(d, kHalves, given ? std::optional<lti::StateSpace>(msd()) : std::nullopt, o);
}

/// The effects found, for the test log (the closing note's corpus table is read from it).
void print(const std::string& name, const DiscrepancyResult& r) {
  std::printf("[corpus] %s: validation NRMSE %.4f -> %.4f", name.c_str(), r.baseline.combined, r.final.combined);
  for (const FoundEffect& e : r.effects) std::printf(" | %s %s", e.name.c_str(), e.params.dump().c_str());
  std::printf("\n");
}

TEST(Discrepancy, CorrectModelOnLinearDataClaimsNoEffect) {
  // The false-positive test: the data are the given model's response plus white noise (1 % of the output).
  const VectorXd u = band_limited_noise(kN, 1), y0 = linear_response(u);
  const DiscrepancyResult r = run(record(u, y0 + white(kN, 0.01 * sd(y0), 2)), true);
  print("no effect, correct model", r);
  EXPECT_TRUE(r.effects.empty());
}

TEST(Discrepancy, InputDelayIsFoundAndMeasured) {
  const VectorXd u = band_limited_noise(kN, 3);
  VectorXd ud = VectorXd::Zero(kN);
  ud.tail(kN - 4) = u.head(kN - 4);  // 4 samples = 40 ms
  const VectorXd y0 = linear_response(ud);
  const DiscrepancyResult r = run(record(u, y0 + white(kN, 0.01 * sd(y0), 4)), true);
  print("input delay 4 samples", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "delay");
  EXPECT_EQ(r.effects[0].params.at("samples").get<int>(), 4);
}

TEST(Discrepancy, PeriodicDisturbanceIsFoundAndMeasured) {
  const VectorXd u = band_limited_noise(kN, 5), y0 = linear_response(u);
  VectorXd y = y0 + white(kN, 0.01 * sd(y0), 6);
  for (Index k = 0; k < kN; ++k) y[k] += 0.2 * std::sin(2 * M_PI * 23.7 * k * kTs + 0.4);
  const DiscrepancyResult r = run(record(u, y), true);
  print("periodic disturbance 23.7 Hz", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "periodic_disturbance");
  EXPECT_NEAR(r.effects[0].params.at("frequency_hz").get<double>(), 23.7, 1e-3);
  EXPECT_NEAR(r.effects[0].params.at("amplitude").get<double>(), 0.2, 0.004);
}

TEST(Discrepancy, DriftIsFoundAndMeasured) {
  const VectorXd u = band_limited_noise(kN, 7), y0 = linear_response(u);
  VectorXd y = y0 + white(kN, 0.01 * sd(y0), 8);
  for (Index k = 0; k < kN; ++k) y[k] += 0.002 * k * kTs;  // 2 mm/s… in units of y per second: 0.4 over 200 s
  const DiscrepancyResult r = run(record(u, y), true);
  print("drift 0.002/s", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "drift");
  EXPECT_NEAR(r.effects[0].params.at("drift_per_second").get<double>(), 0.002, 1e-4);
}

TEST(Discrepancy, SaturatingWienerOutputIsFoundAndMeasured) {
  const VectorXd u = band_limited_noise(kN, 9), y0 = linear_response(u);
  const double level = 1.2 * sd(y0);
  VectorXd y = y0.cwiseMax(-level).cwiseMin(level) + white(kN, 0.01 * sd(y0), 10);
  const DiscrepancyResult r = run(record(u, y), true);
  print("saturating Wiener output", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "saturation");
  EXPECT_NEAR(r.effects[0].params.at("upper").get<double>(), level, 0.02 * level);
  EXPECT_NEAR(r.effects[0].params.at("lower").get<double>(), -level, 0.02 * level);
}

constexpr double kAlpha = 0.1;  // y³ coefficient: at the record's 3σ the stiffness is 2.4× the linear one

/// ÿ + 2ζω ẏ + ω² (y + α y³) = ω² u, RK4 with 10 steps per sample, u held (ZOH).
VectorXd hardening_spring(const VectorXd& u, double alpha) {
  const double w = 2 * M_PI * 5, z = 0.1, h = kTs / 10;
  VectorXd y(u.size());
  double p = 0, v = 0;
  for (Index k = 0; k < u.size(); ++k) {
    y[k] = p;
    const auto acc = [&](double pp, double vv) { return w * w * (u[k] - pp - alpha * pp * pp * pp) - 2 * z * w * vv; };
    for (int s = 0; s < 10; ++s) {
      const double k1p = v, k1v = acc(p, v);
      const double k2p = v + 0.5 * h * k1v, k2v = acc(p + 0.5 * h * k1p, v + 0.5 * h * k1v);
      const double k3p = v + 0.5 * h * k2v, k3v = acc(p + 0.5 * h * k2p, v + 0.5 * h * k2v);
      const double k4p = v + h * k3v, k4v = acc(p + h * k3p, v + h * k3v);
      p += h / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  return y;
}

TEST(Discrepancy, CubicHardeningSpringIsFoundWithTheGivenLinearModel) {
  const VectorXd u = band_limited_noise(kN, 11), y0 = hardening_spring(u, kAlpha);
  const DiscrepancyResult r = run(record(u, y0 + white(kN, 0.01 * sd(y0), 12)), true);
  print("cubic spring, given linear model", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "nonlinear_stiffness");
  // 10 %: the model holds the spring force over each sample (its mid-interval value) where the ODE's varies
  // within it; at 20 samples per period that reads α 8 % high.
  EXPECT_NEAR(r.effects[0].params.at("coefficient").get<double>(), kAlpha, 0.1 * kAlpha);
  EXPECT_LT(r.final.combined, r.baseline.combined / 20);
}

TEST(Discrepancy, CubicHardeningSpringIsFoundWithoutAModel) {
  const VectorXd u = band_limited_noise(kN, 13), y0 = hardening_spring(u, kAlpha);
  const ident::IdentificationData d = record(u, y0 + white(kN, 0.01 * sd(y0), 14));
  // The order from the singular values (6 here): the effect and the error, not a physical coefficient.
  const DiscrepancyResult r = run(d, false);
  print("cubic spring, no model", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "nonlinear_stiffness");
  EXPECT_LT(r.final.combined, r.baseline.combined / 20);
  // With the plant's order 2 the re-estimated core is the spring's, and its coefficient is α (10 %, as above).
  const DiscrepancyResult r2 = run(d, false, 2);
  print("cubic spring, no model, order 2", r2);
  ASSERT_FALSE(r2.effects.empty());
  EXPECT_EQ(r2.effects[0].name, "nonlinear_stiffness");
  EXPECT_NEAR(r2.effects[0].params.at("coefficient").get<double>(), kAlpha, 0.1 * kAlpha);
}


TEST(Discrepancy, SilverboxCubicSpringWithoutAModel) {
#ifdef AMBSTUDIO_SANITIZED_BUILD
  GTEST_SKIP() << "87,000 samples of PEM and re-simulation take minutes instrumented; the release run has them";
#endif
  const std::string path = std::string(AMBSTUDIO_SHARED_DATA) + "/silverbox/SNLS80mV.csv";
  if (!std::ifstream(path)) GTEST_SKIP() << "Silverbox not found at " << path;
  io::ReadOptions ro;
  ro.rate_hz = 1e7 / 16384;
  const ident::IdentificationData d = ident::data_from_record(io::read_time_series(path, ro), {"V1"}, {"V2"});
  // Estimation: the multisine part; validation: the first 32,000 samples of the arrow test (README).
  const DiscrepancyResult r = analyse_discrepancy(d, {{40650, 127400}, {100, 32100}}, std::nullopt);
  print("Silverbox, no model", r);
  std::printf("[corpus] Silverbox RMS error %.3f mV -> %.3f mV\n", 1e3 * r.baseline.rms[0], 1e3 * r.final.rms[0]);
  // README: a linear model is near 14 mV on the whole arrow (less on its first 32,000 samples, which do not
  // extrapolate in amplitude), a linear model with a cubic term 1.8 mV; the goal is under 2 mV.
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "nonlinear_stiffness");
  EXPECT_GT(r.baseline.rms[0], 5e-3);
  EXPECT_LT(r.final.rms[0], 2e-3);
  EXPECT_EQ(r.skip_validation, 0);  // all 32,000 samples scored, from the estimated initial state
}

TEST(Discrepancy, InitialStateOfALinearModelIsRecovered) {
  // Reference: the record is generated here from a known state x0 by the difference equations; the response
  // is affine in x0, so the estimate is exact up to the noise-free rounding.
  const lti::StateSpace g = lti::c2d(msd(), kTs);
  const VectorXd u = band_limited_noise(2000, 31);
  const Eigen::Vector2d x_true(0.7, -3.0);
  VectorXd y(2000);
  VectorXd x = x_true;
  for (Index k = 0; k < 2000; ++k) {
    y[k] = (g.C() * x)(0);
    x = g.A() * x + g.B() * u[k];
  }
  const AugmentedModel m = AugmentedModel::of(g);
  const VectorXd x0 = estimate_initial_state(m, u, y, 0, 500);
  EXPECT_LT((x0 - x_true).norm(), 1e-8 * x_true.norm()) << x0.transpose();
  EXPECT_LT((simulate(m, u, 0, MatrixXd(), x0) - y).cwiseAbs().maxCoeff(), 1e-8);
}

// ---- resonance, cross_coupling, hysteresis, time_variation (effects_dynamic.cpp)

/// ω²/(s² + 2ζω s + ω²) held between samples, by its closed-form step-invariant (ZOH) difference equation
/// y[k] = −a₁ y[k−1] − a₂ y[k−2] + b₁ u[k−1] + b₂ u[k−2] (the step response 1 − e^{−σt}(cos ω_d t + σ/ω_d sin ω_d t)
/// sampled), times `gain`: the reference the fitted frequency, damping and gain are checked against.
VectorXd zoh_resonance(const VectorXd& u, double f, double zeta, double gain) {
  const double w = 2 * M_PI * f, sigma = zeta * w, wd = w * std::sqrt(1 - zeta * zeta), e = std::exp(-sigma * kTs);
  const double c = std::cos(wd * kTs), s = std::sin(wd * kTs);
  const double a1 = -2 * e * c, a2 = e * e, b1 = 1 - e * (c + sigma / wd * s), b2 = e * e + e * (sigma / wd * s - c);
  VectorXd y = VectorXd::Zero(u.size());
  for (Index k = 2; k < u.size(); ++k) y[k] = -a1 * y[k - 1] - a2 * y[k - 2] + gain * (b1 * u[k - 1] + b2 * u[k - 2]);
  y[1] = gain * b1 * u[0];
  return y;
}

TEST(Discrepancy, UnmodelledResonanceIsFoundAndMeasured) {
  // Reference: the plant is the given 5 Hz model plus a 12 Hz, ζ = 0.03 mode of DC gain 0.05 (peak gain 0.83)
  // in parallel, that mode by its closed-form ZOH difference equation (zoh_resonance), not by AugmentedModel.
  const VectorXd u = band_limited_noise(kN, 31), y0 = linear_response(u) + zoh_resonance(u, 12.0, 0.03, 0.05);
  const DiscrepancyResult r = run(record(u, y0 + white(kN, 0.01 * sd(y0), 32)), true);
  print("resonance 12 Hz, zeta 0.03", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "resonance");
  // The data's path is exactly the effect's (ZOH of the same mode): what is left is the 1 % noise's scatter,
  // a few 10⁻⁴ relative in frequency (a sharp peak), a few % in ζ and the gain (their errors trade).
  EXPECT_NEAR(r.effects[0].params.at("frequency_hz").get<double>(), 12.0, 0.012);
  EXPECT_NEAR(r.effects[0].params.at("damping_ratio").get<double>(), 0.03, 0.0015);
  EXPECT_NEAR(r.effects[0].params.at("gain").get<double>(), 0.05, 0.0025);
  EXPECT_LT(r.final.combined, r.baseline.combined / 10);
}

/// Two decoupled modes (5 Hz u1 → y1, 7 Hz u2 → y2): the given model of the coupling test.
lti::StateSpace two_channels() {
  const lti::StateSpace a = msd(), b = msd(2 * M_PI * 7, 0.1);
  MatrixXd A = MatrixXd::Zero(4, 4), B = MatrixXd::Zero(4, 2), C = MatrixXd::Zero(2, 4);
  A.topLeftCorner(2, 2) = a.A(), A.bottomRightCorner(2, 2) = b.A();
  B.block(0, 0, 2, 1) = a.B(), B.block(2, 1, 2, 1) = b.B();
  C.block(0, 0, 1, 2) = a.C(), C.block(1, 2, 1, 2) = b.C();
  lti::StateSpace g(A, B, C, MatrixXd::Zero(2, 2));
  g.set_input_names({"u1", "u2"});
  g.set_output_names({"y1", "y2"});
  return g;
}

TEST(Discrepancy, MissingCrossCouplingIsFoundAndMeasured) {
  // Reference: y1 also gets u2 through a first-order lag c[k] = a c[k−1] + K (1 − a) u2[k−1] (τ = 50 ms,
  // a = e^{−Ts/τ}, K = 0.5), written out here; the given model has no path u2 → y1.
  const double tau = 0.05, a = std::exp(-kTs / tau), K = 0.5;
  MatrixXd u(kN, 2);
  u << band_limited_noise(kN, 33), band_limited_noise(kN, 34);
  const MatrixXd ylin = lti::lsim(lti::c2d(two_channels(), kTs), u).y;
  MatrixXd y = ylin;
  double c = 0;
  for (Index k = 1; k < kN; ++k) c = a * c + K * (1 - a) * u(k - 1, 1), y(k, 0) += c;
  y.col(0) += white(kN, 0.01 * sd(y.col(0)), 35), y.col(1) += white(kN, 0.01 * sd(y.col(1)), 36);
  const DiscrepancyResult r = analyse_discrepancy(ident::IdentificationData{u, y, kTs, {"u1", "u2"}, {"y1", "y2"}}, kHalves, two_channels());
  print("cross-coupling u2 -> y1, first order", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "cross_coupling");
  EXPECT_EQ(r.effects[0].where, "input u2 → output y1");
  EXPECT_EQ(r.effects[0].params.at("order").get<int>(), 1);
  // The path is exactly of the effect's form: only the noise (1 % of y1) is left, 1 % on K and τ is ample.
  EXPECT_NEAR(r.effects[0].params.at("dc_gain").get<double>(), K, 0.01 * K);
  EXPECT_NEAR(r.effects[0].params.at("time_constant_s").get<double>(), tau, 0.01 * tau);
  EXPECT_LT(r.final.combined, r.baseline.combined / 10);
}

TEST(Discrepancy, CrossCouplingOnASingleChannelIsNotPlausible) {
  // Bad input: cross_coupling asked for on a SISO model is a hypothesis without a second channel, reported
  // as not plausible (the delay record's residual correlates with its input, so only the SISO rule stops it).
  const VectorXd u = band_limited_noise(kN, 37);
  VectorXd ud = VectorXd::Zero(kN);
  ud.tail(kN - 4) = u.head(kN - 4);
  DiscrepancyOptions o;
  o.effects = {"cross_coupling"};
  const DiscrepancyResult r = analyse_discrepancy(record(u, linear_response(ud)), kHalves, msd(), o);
  EXPECT_TRUE(r.effects.empty());
  ASSERT_EQ(r.rounds.size(), 1u);
  ASSERT_EQ(r.rounds[0].hypotheses.size(), 1u);
  EXPECT_FALSE(r.rounds[0].hypotheses[0].evidence.plausible);
  EXPECT_FALSE(r.rounds[0].hypotheses[0].fitted);
}

/// The play operator written out: the output holds until the input is more than w/2 away, then follows.
VectorXd backlash(const VectorXd& u, double w) {
  VectorXd o(u.size());
  o[0] = u[0];
  for (Index k = 1; k < u.size(); ++k) o[k] = std::clamp(o[k - 1], u[k] - w / 2, u[k] + w / 2);
  return o;
}

TEST(Discrepancy, InputBacklashIsFoundAndMeasured) {
  // Reference: the given linear plant driven through a play of width 0.5 (input units; the input's s.d. is 1),
  // the play written out here (backlash), the plant by lsim.
  const VectorXd u = band_limited_noise(kN, 38), y0 = linear_response(backlash(u, 0.5));
  const DiscrepancyResult r = run(record(u, y0 + white(kN, 0.01 * sd(y0), 39)), true);
  print("input backlash width 0.5", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "hysteresis");
  EXPECT_EQ(r.effects[0].params.at("at").get<std::string>(), "input");
  // The same operator as the data's: 2 % covers the 1 % noise's scatter.
  EXPECT_NEAR(r.effects[0].params.at("width").get<double>(), 0.5, 0.02 * 0.5);
  EXPECT_LT(r.final.combined, r.baseline.combined / 10);
}

TEST(Discrepancy, OutputHysteresisIsFoundAndMeasured) {
  // Reference: a sensor with play, the given plant's response through backlash() of width 0.2 output s.d.
  const VectorXd u = band_limited_noise(kN, 43), y_lin = linear_response(u);
  const double w = 0.2 * sd(y_lin);
  const VectorXd y0 = backlash(y_lin, w);
  const DiscrepancyResult r = run(record(u, y0 + white(kN, 0.01 * sd(y0), 44)), true);
  print("output hysteresis width " + std::to_string(w), r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "hysteresis");
  EXPECT_EQ(r.effects[0].params.at("at").get<std::string>(), "output");
  EXPECT_NEAR(r.effects[0].params.at("width").get<double>(), w, 0.02 * w);  // the same operator: noise only
  EXPECT_LT(r.final.combined, r.baseline.combined / 5);
}

TEST(Discrepancy, SlowlyVaryingGainIsFoundAndMeasured) {
  // Reference: the given plant's response times 1 + 0.002 t (t from the record's start: 1.4 at 200 s), written
  // out here.
  const VectorXd u = band_limited_noise(kN, 40), y0 = linear_response(u);
  VectorXd y = y0;
  for (Index k = 0; k < kN; ++k) y[k] *= 1 + 0.002 * k * kTs;
  y += white(kN, 0.01 * sd(y0), 41);
  const DiscrepancyResult r = run(record(u, y), true);
  print("gain varying 0.002/s", r);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "time_variation");
  // Least squares of an exact model: the noise's scatter on g is ~10⁻⁶/s; 1 % is ample and still fails a
  // rate fitted with the wrong time origin (that error is a whole 0.002 · t₀ of gain).
  EXPECT_NEAR(r.effects[0].params.at("gain_rate_per_second").get<double>(), 0.002, 2e-5);
  EXPECT_LT(r.final.combined, r.baseline.combined / 10);
}

TEST(Discrepancy, NewStagesSimulateAsWrittenOutAndRoundTrip) {
  // Reference: each new stage of AugmentedModel against its definition written out here — the parallel path
  // as lsim of the core plus lsim of the path, the input play as backlash(), the output play and gain rate
  // by the formula; then the model written and read back simulates the same bits.
  const lti::StateSpace core = lti::c2d(msd(), kTs);
  const lti::StateSpace path = lti::c2d(msd(2 * M_PI * 12, 0.05), kTs);
  const VectorXd u = band_limited_noise(2000, 42);
  AugmentedModel m = AugmentedModel::of(core);
  m.paths.push_back({0, 0, path});
  const VectorXd parallel = lti::lsim(core, u).y.col(0) + lti::lsim(path, u).y.col(0);
  EXPECT_LT((simulate(m, u).col(0) - parallel).cwiseAbs().maxCoeff(), 1e-12);

  m.inputs[0].play = 0.2;
  const VectorXd ub = backlash(u, 0.2);
  const VectorXd played = lti::lsim(core, ub).y.col(0) + lti::lsim(path, ub).y.col(0);
  EXPECT_LT((simulate(m, u).col(0) - played).cwiseAbs().maxCoeff(), 1e-12);

  m.outputs[0].play = 0.05, m.outputs[0].gain_rate = 0.01;
  const VectorXd yp = backlash(played, 0.05);
  const MatrixXd y = simulate(m, u, 100);
  for (Index k = 0; k < y.rows(); k += 97) EXPECT_NEAR(y(k, 0), (1 + 0.01 * (100 + k) * kTs) * yp[k], 1e-12) << k;

  const AugmentedModel back = augmented_model_from_json(augmented_model_to_json(m), "test");
  ASSERT_EQ(back.paths.size(), 1u);
  EXPECT_EQ(simulate(back, u, 100), y);
  // A file of this format from before these stages (no "play", "gain_rate_per_second", "paths") still reads.
  nlohmann::json old = augmented_model_to_json(AugmentedModel::of(core));
  old.erase("paths");
  old["inputs"][0].erase("play");
  old["outputs"][0].erase("play"), old["outputs"][0].erase("gain_rate_per_second");
  EXPECT_EQ(simulate(augmented_model_from_json(old, "old"), u), simulate(AugmentedModel::of(core), u));
  nlohmann::json bad = augmented_model_to_json(m);
  bad["paths"][0]["input"] = 3;
  EXPECT_THROW(augmented_model_from_json(bad, "bad"), InvalidInput);
}

// ---- bad input: each a clear InvalidInput (NumericalFailure for an unstable model no predictor corrects)

TEST(Discrepancy, RefusesDataAndModelThatDisagree) {
  const VectorXd u = band_limited_noise(kN, 21), y = linear_response(u);
  lti::StateSpace other = msd();
  other.set_output_names({"position"});
  EXPECT_THROW(analyse_discrepancy(record(u, y), kHalves, other), InvalidInput);
  MatrixXd u2(kN, 2);
  u2 << u, u;
  EXPECT_THROW(analyse_discrepancy(ident::IdentificationData{u2, y, kTs, {"u", "v"}, {"y"}}, kHalves, msd()), InvalidInput);
  lti::StateSpace wrong_ts = lti::c2d(msd(), 2 * kTs);
  EXPECT_THROW(analyse_discrepancy(record(u, y), kHalves, wrong_ts), InvalidInput);
}

TEST(Discrepancy, RefusesBadRangesShortDataNaNAndUnknownEffects) {
  const VectorXd u = band_limited_noise(kN, 22), y = linear_response(u);
  const auto d = record(u, y);
  EXPECT_THROW(analyse_discrepancy(d, {{0, 12000}, {10000, kN}}, msd()), InvalidInput);   // overlap
  EXPECT_THROW(analyse_discrepancy(d, {{0, 10000}, {10000, kN + 1}}, msd()), InvalidInput);  // beyond the data
  EXPECT_THROW(analyse_discrepancy(d, {{0, 500}, {500, 1000}}, msd()), InvalidInput);   // too short for the signature
  ident::IdentificationData bad = d;
  bad.y(15000, 0) = std::nan("");
  EXPECT_THROW(analyse_discrepancy(bad, kHalves, msd()), InvalidInput);
  DiscrepancyOptions o;
  o.effects = {"delay", "gremlins"};
  try {
    analyse_discrepancy(d, kHalves, msd(), o);
    ADD_FAILURE() << "an unknown effect was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("gremlins"), std::string::npos) << e.what();
  }
}

/// An open-loop unstable plant, 1/(s² + s − 4) (poles +1.56 and −2.56 rad/s), as an AMB's is.
lti::StateSpace unstable_plant() {
  Eigen::Matrix2d A;
  A << 0, 1, 4, -1;
  lti::StateSpace g(A, Eigen::Vector2d(0, 1), Eigen::RowVector2d(1, 0), MatrixXd::Zero(1, 1));
  g.set_input_names({"u"});
  g.set_output_names({"y"});
  return g;
}

/// The plant in closed loop with a discrete PD controller u = r − 40 y − 8 Δy/Ts (closed-loop poles near
/// s² + 9 s + 36), the plant seeing u `delay` samples late; y is measured with 1 % white noise, which the
/// controller feeds back. Returns the record of the plant's input u and the measured y, by the difference
/// equations here (the reference: the effect and its size are set by hand).
ident::IdentificationData closed_loop_record(int delay, unsigned seed) {
  const lti::StateSpace g = lti::c2d(unstable_plant(), kTs);
  const VectorXd r = 20 * band_limited_noise(kN, seed);
  VectorXd u(kN), y(kN), y_true(kN);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  std::mt19937_64 rng(seed + 100);
  std::normal_distribution<double> noise(0.0, 1.0);
  double previous = 0, scale = 0;
  for (Index k = 0; k < kN; ++k) {
    y_true[k] = (g.C() * x)(0);
    y[k] = y_true[k] + scale * noise(rng);
    u[k] = r[k] - 40 * y[k] - 8 * (y[k] - previous) / kTs;
    previous = y[k];
    x = g.A() * x + g.B() * u[std::max<Index>(k - delay, 0)];
    if (k == 999) scale = 0.01 * sd(y_true.head(1000));  // 1 % of the settled output's spread
  }
  return record(u, y);
}

TEST(Discrepancy, AnUnstableModelPredictsAndACorrectOneClaimsNoEffect) {
  // The false-positive test for prediction: closed-loop data of the unstable plant, its correct model. The
  // predictor mirrors the unstable pole, e^{1.56·Ts} → e^{−1.56·Ts} (Anderson & Moore 4.4), and its residual
  // is the innovation: the measurement noise, 1 % of y.
  const DiscrepancyResult r = analyse_discrepancy(closed_loop_record(0, 23), kHalves, unstable_plant());
  print("closed loop, unstable plant, correct model", r);
  EXPECT_TRUE(r.prediction);
  EXPECT_NE(r.model_source.find("one-step prediction"), std::string::npos) << r.model_source;
  const Eigen::VectorXcd poles = r.model.response_core().A().eigenvalues();
  EXPECT_NEAR(poles.cwiseAbs().maxCoeff(), std::exp(-1.5616 * kTs), 1e-4);
  EXPECT_TRUE(r.effects.empty());
  EXPECT_LT(r.baseline.combined, 0.02);
}

TEST(Discrepancy, AnUnstablePlantsUnmodelledDelayIsFoundByPrediction) {
  const DiscrepancyResult r = analyse_discrepancy(closed_loop_record(3, 25), kHalves, unstable_plant());
  print("closed loop, unstable plant, input delay 3 samples", r);
  EXPECT_TRUE(r.prediction);
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "delay");
  EXPECT_EQ(r.effects[0].params.at("samples").get<int>(), 3);
  EXPECT_LT(r.final.combined, 0.5 * r.baseline.combined);
  // The augmented model, prediction gain included, reads back and predicts the same bits.
  const AugmentedModel back = augmented_model_from_json(augmented_model_to_json(r.model), "test");
  const ident::IdentificationData d = closed_loop_record(3, 25);
  EXPECT_EQ(simulate(back, d.u, 0, d.y), simulate(r.model, d.u, 0, d.y));
  EXPECT_THROW(simulate(back, d.u), InvalidInput);  // a predictor needs the measured outputs
}

TEST(Discrepancy, SaysSoForAnUnstableModeTheOutputsDoNotSee) {
  // x₂ grows and never reaches y: no correction can stabilise it, so nothing can be scored.
  const VectorXd u = band_limited_noise(kN, 23), y = linear_response(u);
  lti::StateSpace hidden(Eigen::Vector2d(-1, 2).asDiagonal(), Eigen::Vector2d(1, 1), Eigen::RowVector2d(1, 0), MatrixXd::Zero(1, 1));
  hidden.set_input_names({"u"});
  hidden.set_output_names({"y"});
  try {
    analyse_discrepancy(record(u, y), kHalves, hidden);
    ADD_FAILURE() << "an undetectable unstable model was scored";
  } catch (const NumericalFailure& e) {
    EXPECT_NE(std::string(e.what()).find("unstable"), std::string::npos) << e.what();
  }
}

TEST(Discrepancy, RestrictedLibraryAndAugmentedModelRoundTrip) {
  // --effects restricts the library: the delay record with only bias and drift allowed finds no delay.
  const VectorXd u = band_limited_noise(kN, 24);
  VectorXd ud = VectorXd::Zero(kN);
  ud.tail(kN - 4) = u.head(kN - 4);
  const VectorXd y = linear_response(ud);
  DiscrepancyOptions o;
  o.effects = {"bias", "drift"};
  const DiscrepancyResult restricted = analyse_discrepancy(record(u, y), kHalves, msd(), o);
  for (const FoundEffect& e : restricted.effects) EXPECT_NE(e.name, "delay");
  // The augmented model written and read back simulates the same bits.
  const DiscrepancyResult r = run(record(u, y), true);
  const AugmentedModel back = augmented_model_from_json(augmented_model_to_json(r.model), "test");
  EXPECT_EQ(simulate(back, u), simulate(r.model, u));
  EXPECT_EQ(report_to_json(r).at("format"), kReportFormat);
}

}  // namespace
}  // namespace ambstudio::discrepancy
