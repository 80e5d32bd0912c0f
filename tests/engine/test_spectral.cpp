// Spectral estimates against closed forms (white-noise level, AR(1) spectrum), ETFE against the
// state-space frequency response (second method), decimation (3.20)–(3.22), AM demodulation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/errors.hpp"
#include "lti/frequency_response.hpp"
#include "lti/simulate.hpp"
#include "signals/excitation.hpp"
#include "spectral/decimate.hpp"
#include "spectral/demodulate.hpp"
#include "spectral/fft.hpp"
#include "spectral/spectra.hpp"
#include "spectral/streaming_decimator.hpp"
#include "stats/moments.hpp"

using namespace ambstudio;
using namespace ambstudio::spectral;
constexpr double kPi = std::numbers::pi;

namespace {
Eigen::VectorXd white(Eigen::Index n, unsigned seed, double sd = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, sd);
  return Eigen::VectorXd::NullaryExpr(n, [&] { return g(rng); });
}
}  // namespace

TEST(Fft, InverseRestoresSignal) {
  const Eigen::VectorXd x = white(1001, 1);
  EXPECT_LT((inverse_fft_real(fft_real(x), 1001) - x).norm(), 1e-12 * x.norm());
}

TEST(Welch, WhiteNoiseLevelAndParseval) {
  const double fs = 1000, sd = 0.3;
  const Eigen::VectorXd x = white(200000, 2, sd);
  const Spectrum s = welch_psd(x, fs, {.segment_length = 512});
  // One-sided white PSD = σ² / (fs/2).
  const double level = s.values.segment(5, s.values.size() - 10).mean();
  EXPECT_NEAR(level, sd * sd / (fs / 2), 0.02 * sd * sd / (fs / 2));
  const double df = s.frequencies_hz(1);
  EXPECT_NEAR(s.values.sum() * df, sd * sd, 0.03 * sd * sd);
}

TEST(BlackmanTukey, Ar1SpectrumMatchesClosedForm) {
  // x[n] = a x[n−1] + e[n]: S(f) = (2/fs) σ² / |1 − a e^{−jω}|².
  const double a = 0.8, fs = 100;
  const Eigen::VectorXd e = white(200000, 3);
  Eigen::VectorXd x(e.size());
  x(0) = e(0);
  for (Eigen::Index n = 1; n < x.size(); ++n) x(n) = a * x(n - 1) + e(n);
  const Spectrum bt = blackman_tukey_psd(x, fs, 200);
  const Spectrum w = welch_psd(x, fs, {.segment_length = 1024});
  for (double f : {5.0, 15.0, 30.0}) {
    const double wn = 2 * kPi * f / fs;
    const double exact = 2.0 / fs / std::norm(1.0 - a * std::polar(1.0, -wn));
    const auto kb = Eigen::Index(std::round(f / bt.frequencies_hz(1)));
    const auto kw = Eigen::Index(std::round(f / w.frequencies_hz(1)));
    EXPECT_NEAR(bt.values(kb) / exact, 1.0, 0.1) << f;
    EXPECT_NEAR(w.values(kw) / exact, 1.0, 0.1) << f;
  }
}

TEST(Etfe, PeriodicMultisineGivesTheExactFrequencyResponse) {
  // Second method: lsim of a discrete system driven by two periods of a multisine; the ETFE of the second
  // period equals G(e^{jωT}) at the excited lines.
  const double fs = 1000;
  const lti::StateSpace G = lti::StateSpace((Eigen::MatrixXd(2, 2) << 1.6, -0.8, 1, 0).finished(),
                                            (Eigen::MatrixXd(2, 1) << 1, 0).finished(),
                                            (Eigen::MatrixXd(1, 2) << 0.1, 0.05).finished(), Eigen::MatrixXd::Zero(1, 1), 1 / fs);
  signals::MultisineOptions o{.f0_hz = 2, .f1_hz = 200, .timing = {1.0, fs}, .seed = 4};
  const Eigen::VectorXd period = signals::multisine(o).values.col(0);
  Eigen::MatrixXd u(2000, 1);
  u << period, period;
  const Eigen::VectorXd y = lti::lsim(G, u).y.col(0);
  // Transient of the poles (|z| ≈ 0.89) dies out well within one period.
  const CrossSpectrum est = etfe(period, y.tail(1000), fs);
  ASSERT_EQ(est.values.size(), 199);
  lti::TransferMatrixEvaluator ev(G);
  for (Eigen::Index k = 0; k < est.values.size(); ++k) {
    const auto exact = ev.at_frequency(est.frequencies_hz(k))(0, 0);
    EXPECT_LT(std::abs(est.values(k) - exact), 1e-9 * std::abs(exact)) << est.frequencies_hz(k);
  }
  // H1 estimate from random noise agrees within a few percent away from the band edges.
  Eigen::MatrixXd wn = white(100000, 5);
  const Eigen::VectorXd yn = lti::lsim(G, wn).y.col(0);
  const CrossSpectrum h1 = transfer_estimate(wn.col(0), yn, fs, {.segment_length = 1000});
  for (Eigen::Index k : {20, 100, 300}) {
    const auto exact = ev.at_frequency(h1.frequencies_hz(k))(0, 0);
    EXPECT_LT(std::abs(h1.values(k) - exact), 0.05 * std::abs(exact));
  }
  const Spectrum coh = coherence(wn.col(0), yn, fs, {.segment_length = 1000});
  EXPECT_GT(coh.values.segment(10, 400).minCoeff(), 0.99);  // noise-free linear system
}

TEST(Decimate, KeepsThePassbandRejectsAliasesAndRescalesByIqr) {
  const double fs = 1e6;
  const int factor = 14;  // 71.4 kHz, the reference's choice (table 3.2)
  const Eigen::Index N = 140000;
  Eigen::MatrixXd x(N, 2);
  for (Eigen::Index n = 0; n < N; ++n) {
    x(n, 0) = std::sin(2 * kPi * 1000 * n / fs);   // passband
    x(n, 1) = std::sin(2 * kPi * 60000 * n / fs);  // above the new Nyquist (35.7 kHz): would alias
  }
  const DecimationResult r = decimate(x, fs, factor);
  EXPECT_NEAR(r.sample_rate_hz, fs / factor, 1e-9);
  EXPECT_NEAR(r.values.col(0).cwiseAbs().maxCoeff(), 1.0, 0.01);
  EXPECT_LT(r.values.col(1).cwiseAbs().maxCoeff(), 0.01);  // > 40 dB rejection
  EXPECT_EQ(r.first_sample % factor, 0);
  EXPECT_GE(r.first_sample, 56);  // half the automatic order 8·14
  // (3.20) with (3.22): rescaling restores the original IQR and mean.
  Eigen::VectorXd orig = white(10000, 6), dec = 0.5 * orig.array() + 3.0;
  const double alpha = rescale_to(orig, dec, Rescaling::InterquartileRange);
  EXPECT_NEAR(alpha, 2.0, 1e-12);
  EXPECT_NEAR(stats::interquartile_range(dec), stats::interquartile_range(orig), 1e-12);
  EXPECT_NEAR(dec.mean(), orig.mean(), 1e-12);
  EXPECT_THROW(decimate(x.topRows(20), fs, factor), InvalidInput);
  EXPECT_THROW(decimate(x, fs, 0), InvalidInput);
}

TEST(Demodulate, RecoversTheEnvelopeOfASwitchingRipple) {
  // A 30 kHz ripple (the amplifiers' switching frequency) whose amplitude carries a 100 Hz position signal.
  const double fs = 1e6;
  const Eigen::Index N = 100000;
  Eigen::VectorXd x(N), env(N);
  for (Eigen::Index n = 0; n < N; ++n) {
    const double t = n / fs;
    env(n) = 0.2 * (1 + 0.5 * std::sin(2 * kPi * 100 * t));
    x(n) = 1.5 + env(n) * std::sin(2 * kPi * 30000 * t);  // plus a DC bias current
  }
  const Eigen::VectorXd d = am_demodulate(x, fs, {.band_low_hz = 20000, .band_high_hz = 40000, .envelope_cutoff_hz = 2000, .filter_order = 512});
  double worst = 0;
  for (Eigen::Index n = 2000; n < N - 2000; ++n) worst = std::max(worst, std::abs(d(n) - env(n)));
  EXPECT_LT(worst, 0.02 * 0.2);
}

TEST(StreamingDecimator, MatchesBatchDecimationAndEmitsEveryOutput) {
  // Second method: the streaming decimator against decimate() on the same record (same filter).
  const Eigen::Index N = 20000;
  const int factor = 25;
  Eigen::MatrixXd x(N, 2);
  x.col(0) = white(N, 11);
  for (Eigen::Index n = 0; n < N; ++n) x(n, 1) = std::sin(2 * kPi * 0.003 * n);
  std::vector<double> out;
  StreamingDecimator s(2, 1e6, factor, [&](const double* row) { out.insert(out.end(), row, row + 2); });
  for (Eigen::Index n = 0; n < N; ++n) {
    const double row[2] = {x(n, 0), x(n, 1)};
    s.push(row);
  }
  s.finish();
  EXPECT_EQ(s.written(), N / factor);
  const DecimationResult b = decimate(x, 1e6, factor);  // transients discarded
  const Eigen::Index offset = b.first_sample / factor;
  for (Eigen::Index i = 0; i < b.values.rows(); ++i)
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(out[(offset + i) * 2 + c], b.values(i, c), 1e-12);
}
