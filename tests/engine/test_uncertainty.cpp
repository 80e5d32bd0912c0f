// engine/uncertainty: the weight fitters of reference section 4.4.3 on ETFEs whose true weight is known by
// construction (|W(jω)| of a chosen zero-pole-gain model, optionally times complex Gaussian noise), closed forms
// of the preprocessing and of first-order Bode asymptotes, and the bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "core/errors.hpp"
#include "invalid_input.hpp"
#include "lti/frequency_response.hpp"
#include "uncertainty/lowest_order_weight_fit.hpp"
#include "uncertainty/magnitude_data.hpp"
#include "uncertainty/peak_envelope.hpp"
#include "uncertainty/thesis_weight_fit.hpp"
#include "uncertainty/weight_fit.hpp"

using namespace ambstudio;
using namespace ambstudio::uncertainty;
using ambstudio::testing::invalid_input_message;
using cd = std::complex<double>;
namespace fs = std::filesystem;

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// A conjugate pair of natural frequency f (Hz) and damping zeta.
std::vector<cd> pair(double f, double zeta) {
  const double w = kTwoPi * f;
  return {cd(-zeta * w, w * std::sqrt(1 - zeta * zeta)), cd(-zeta * w, -w * std::sqrt(1 - zeta * zeta))};
}

// The weight behind the synthetic ETFE, shaped like the additive weight of figure 4.6(b): a zero at 40 Hz, a
// lightly damped mode at 150 Hz (ζ = 0.15), a zero pair at 600 Hz (ζ = 0.5), real poles at 2 and 3 kHz.
lti::ZeroPoleGain true_weight() {
  lti::ZeroPoleGain w;
  w.zeros = pair(600, 0.5);
  w.zeros.push_back(-kTwoPi * 40);
  w.poles = pair(150, 0.15);
  w.poles.push_back(-kTwoPi * 2000);
  w.poles.push_back(-kTwoPi * 3000);
  w.gain = 2e-3;
  return w;
}

// E_k = |W(j2πf_k)|·|1 + σ(n₁ + j·n₂)/√2| at the DFT bins f_k = 2.5·k Hz, k = 1 … 1000 (n₁, n₂ standard normal,
// std::mt19937 with `seed`): an ETFE with complex noise of relative size σ, whose dips go far below |W| and whose
// peaks a few dB above it, as measured ones do.
MagnitudeData synthetic_etfe(const lti::ZeroPoleGain& w, double sigma, unsigned seed) {
  MagnitudeData d;
  d.frequency_hz.resize(1000);
  d.magnitude.resize(1000);
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Index k = 0; k < 1000; ++k) {
    const double f = 2.5 * static_cast<double>(k + 1);
    const double re = normal(rng), im = normal(rng);
    d.frequency_hz(k) = f;
    d.magnitude(k) = std::abs(w(cd(0, kTwoPi * f))) * std::abs(cd(1 + sigma * re / std::sqrt(2.0), sigma * im / std::sqrt(2.0)));
  }
  return d;
}

// |W(j2πf)| at n log-spaced frequencies from f0 to f1, no noise.
MagnitudeData sampled(const lti::ZeroPoleGain& w, double f0, double f1, int n) {
  const std::vector<double> f = lti::logspace_hz(f0, f1, n);
  MagnitudeData d;
  d.frequency_hz = Eigen::Map<const Eigen::VectorXd>(f.data(), n);
  d.magnitude = d.frequency_hz.unaryExpr([&w](double x) { return std::abs(w(cd(0, kTwoPi * x))); });
  return d;
}

bool all_in_left_half_plane(const std::vector<cd>& roots) {
  for (const cd r : roots)
    if (!(r.real() < 0)) return false;
  return true;
}

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("ambstudio_uncertainty_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

// Reference: steps 1–5 of section 4.4.3 by hand on seven samples an octave apart. Three intervals of a factor 4
// each over 1 … 64 Hz hold {1, 2}, {4, 8}, {16, 32, 64} Hz.
TEST(PeakEnvelope, StepsOneToFiveAndTheUpperEnvelopeByHand) {
  MagnitudeData d;
  d.frequency_hz = (Eigen::VectorXd(7) << 1, 2, 4, 8, 16, 32, 64).finished();
  const Eigen::VectorXd db = (Eigen::VectorXd(7) << 0, 6, -4, 2, 10, 4, -2).finished();
  d.magnitude = db.unaryExpr([](double x) { return std::pow(10.0, x / 20); });
  const PeakEnvelope e = peak_envelope(d, 3);
  // Peaks: the first sample (step 3), 2 Hz, 8 Hz, 16 Hz (step 4), the last sample (step 3).
  EXPECT_EQ(e.peaks, (std::vector<Eigen::Index>{0, 1, 3, 4, 6}));
  // Straight lines in dB over log f: 4 Hz lies halfway (in log f) between 2 Hz (6 dB) and 8 Hz (2 dB); 32 Hz halfway
  // between 16 Hz (10 dB) and 64 Hz (−2 dB).
  EXPECT_NEAR(e.db(2), 4.0, 1e-12);
  EXPECT_NEAR(e.db(5), 4.0, 1e-12);
  EXPECT_NEAR(e.db(0), 0.0, 1e-12);
  EXPECT_NEAR(e.db(6), -2.0, 1e-12);
  // The upper envelope is not pinned to the end samples: constant 6 dB below 2 Hz and 10 dB above 16 Hz.
  const Eigen::VectorXd u = upper_envelope(d, 3);
  EXPECT_NEAR(u(0), 6.0, 1e-12);
  EXPECT_NEAR(u(2), 4.0, 1e-12);
  EXPECT_NEAR(u(5), 10.0, 1e-12);
  EXPECT_NEAR(u(6), 10.0, 1e-12);
  // One interval: the highest sample and the two ends.
  EXPECT_EQ(peak_envelope(d, 1).peaks, (std::vector<Eigen::Index>{0, 4, 6}));
}

// Reference: the first-order Bode asymptotes themselves. |1/(1 + jf/100)| falls 3.01 dB below its DC value at
// exactly 100 Hz, so the fitter's first (and only) proposal is a pole at the sample before the one where the
// error passes −3 dB: within two grid steps of 100 Hz, and the exact first-order term then follows the data.
TEST(ThesisWeightFit, FirstOrderLagAndLeadAreFoundAtTheirCorners) {
  const double step = std::pow(1e4, 1.0 / 399);  // 400 samples over 1 Hz … 10 kHz
  const MagnitudeData lag = sampled({{}, {-kTwoPi * 100}, kTwoPi * 100 * 5.0}, 1, 1e4, 400);  // DC gain 5
  const WeightFit a = fit_weight_thesis(lag);
  ASSERT_EQ(a.order_num, 0);
  ASSERT_EQ(a.order_den, 1);
  EXPECT_GT(-a.weight.poles[0].real(), kTwoPi * 100 / (step * step));
  EXPECT_LE(-a.weight.poles[0].real(), kTwoPi * 100);
  EXPECT_NEAR(std::abs(a.weight(cd(0, kTwoPi * 1.0))), 5.0 / std::abs(cd(1, 0.01)), 1e-9);  // step 1: the DC value
  EXPECT_TRUE(a.within_tolerance);
  EXPECT_EQ(a.iterations, 1);
  // A lead (1 + s/ω₁)/(1 + s/ω₂): a zero near 100 Hz and a pole near 1 kHz.
  const MagnitudeData lead = sampled({{-kTwoPi * 100}, {-kTwoPi * 1000}, 10.0}, 1, 1e4, 400);
  const WeightFit b = fit_weight_thesis(lead);
  ASSERT_EQ(b.order_num, 1);
  ASSERT_EQ(b.order_den, 1);
  EXPECT_NEAR(-b.weight.zeros[0].real() / kTwoPi, 100, 100 * (step * step - 1));
  EXPECT_NEAR(-b.weight.poles[0].real() / kTwoPi, 1000, 1000 * 0.1);
  EXPECT_LT(b.deviation.max_envelope_error_db, 3.0);
}

// Reference: the noise-free |W| of the figure-4.6-like weight; the fit is judged by its own criterion (step 3(b)).
TEST(ThesisWeightFit, NoiseFreeEtfeIsFollowedWithinTheThresholds) {
  const MagnitudeData d = synthetic_etfe(true_weight(), 0.0, 1);
  const WeightFit fit = fit_weight_thesis(d);
  EXPECT_TRUE(fit.within_tolerance) << fit.description;
  EXPECT_LE(fit.deviation.max_envelope_error_db, 3.0);
  EXPECT_TRUE(all_in_left_half_plane(fit.weight.poles));
  EXPECT_TRUE(all_in_left_half_plane(fit.weight.zeros));
  std::cout << "thesis, noise-free: " << fit.order_num << " zeros, " << fit.order_den << " poles, under "
            << fit.deviation.max_under_db << " dB, over " << fit.deviation.max_over_db << " dB\n";
}

// Footnote 16: the step acceleration proposes fewer poles and zeros for the same ETFE; footnote 13: a larger pole
// threshold than zero threshold keeps the fit above the peak curve (conservative), the converse below it.
TEST(ThesisWeightFit, StepAccelerationAndUnequalThresholds) {
  const MagnitudeData d = synthetic_etfe(true_weight(), 0.4, 4);
  ThesisWeightFitOptions plain;
  plain.accelerate = false;
  const WeightFit fast = fit_weight_thesis(d), slow = fit_weight_thesis(d, plain);
  EXPECT_LT(fast.iterations, slow.iterations);
  std::cout << "thesis, noisy (sigma 0.4): " << fast.order_num << " zeros, " << fast.order_den << " poles, under "
            << fast.deviation.max_under_db << " dB, over " << fast.deviation.max_over_db << " dB, "
            << fast.iterations << " proposals (" << slow.iterations << " without footnote 16)\n";
  const PeakEnvelope p = peak_envelope(d, 12);
  const auto mean_above = [&](double zero_db, double pole_db) {
    ThesisWeightFitOptions o;
    o.zero_threshold_db = zero_db, o.pole_threshold_db = pole_db;
    const WeightFit f = fit_weight_thesis(d, o);
    return (weight_magnitude_db(f.weight, d.frequency_hz) - p.db).mean();
  };
  const double conservative = mean_above(1, 6), optimistic = mean_above(6, 1);
  EXPECT_GT(conservative, 0.5);
  EXPECT_LT(optimistic, -0.5);
}

// Reference: a noise-free resonance 1/(1 + 2ζs/ω₀ + s²/ω₀²), ζ = 0.2 at 100 Hz (an 8 dB peak): one pole cannot
// follow it within 0.5 dB, two can exactly, so the fitter stops at order 2 near the true poles.
// A real mismatch ETFE (the self-sensing DCM module, 85 lines 5–26 Hz): the weight, evaluated on a dense grid
// of 200,001 points from a decade below to a decade above the data (a second method: the fitter sees only its
// samples, guards and resonances), never rises more than the tolerance above the upper envelope U extended as
// the README defines it (linear in log f between samples, constant beyond). Before the resonance check, a pole
// pair of ζ = 10⁻³ at 4.352 Hz rose 46 dB above the data there, unseen.
TEST(LowestOrderWeightFit, NoPolePairRisesUnseenBetweenOrBeyondTheSamples) {
  const MagnitudeData d = read_magnitude_data(std::string(AMBSTUDIO_SOURCE_DIR) + "/tests/fixtures/uncertainty/dcm_mismatch_i1.csv");
  const WeightFit fit = fit_weight_lowest_order(d, {});
  const Eigen::VectorXd U = upper_envelope(d, 12);
  const Eigen::Index n = d.frequency_hz.size();
  const double f0 = d.frequency_hz(0) / 10, f1 = 10 * d.frequency_hz(n - 1);
  Eigen::VectorXd f(200001);
  for (Eigen::Index k = 0; k < f.size(); ++k) f(k) = f0 * std::pow(f1 / f0, static_cast<double>(k) / 200000);
  const Eigen::VectorXd W = weight_magnitude_db(fit.weight, f);
  double worst = -1e300;
  for (Eigen::Index k = 0; k < f.size(); ++k) {
    double u = U(0);
    if (f(k) >= d.frequency_hz(n - 1)) u = U(n - 1);
    else if (f(k) > d.frequency_hz(0)) {
      const Eigen::Index j = std::upper_bound(d.frequency_hz.data(), d.frequency_hz.data() + n, f(k)) - d.frequency_hz.data();
      const double t = std::log(f(k) / d.frequency_hz(j - 1)) / std::log(d.frequency_hz(j) / d.frequency_hz(j - 1));
      u = U(j - 1) + t * (U(j) - U(j - 1));
    }
    worst = std::max(worst, W(k) - u);
  }
  EXPECT_LE(worst, 3.0 + 0.05) << fit.description;  // the tolerance, to the dense grid's resolution
  EXPECT_LE(fit.deviation.max_under_db, 1e-9);
}

TEST(LowestOrderWeightFit, NoiseFreeResonanceIsFoundAtOrderTwo) {
  const std::vector<cd> poles = pair(100, 0.2);
  const MagnitudeData d = sampled({{}, poles, std::norm(poles[0])}, 1, 1e4, 300);
  LowestOrderWeightFitOptions o;
  o.tol_db = 0.5;
  const WeightFit fit = fit_weight_lowest_order(d, o);
  ASSERT_EQ(fit.order_den, 2) << fit.description;
  EXPECT_TRUE(fit.within_tolerance);
  EXPECT_LE(fit.deviation.max_over_db, 0.5);
  EXPECT_LE(fit.deviation.max_under_db, 1e-9);
  for (const cd p : fit.weight.poles)
    EXPECT_LT(std::min(std::abs(p - poles[0]), std::abs(p - poles[1])), 0.02 * std::abs(poles[0])) << p;
}

// The goal: the noisy figure-4.6-like ETFE over-bounded within 3 dB at order ≤ 8 (the thesis needed 48
// zeros and 58 poles for 3 dB), covering every sample, stable and minimum phase, with a state-space realization
// whose response is the weight's.
TEST(LowestOrderWeightFit, OverBoundsTheNoisyEtfeWithinThreeDbAtOrderEightOrLess) {
  for (const unsigned seed : {4u, 5u}) {
    const MagnitudeData d = synthetic_etfe(true_weight(), 0.4, seed);
    const WeightFit fit = fit_weight_lowest_order(d);
    EXPECT_TRUE(fit.within_tolerance) << fit.description;
    EXPECT_LE(fit.order_den, 8);
    EXPECT_LE(fit.order_num, fit.order_den);
    EXPECT_LE(fit.deviation.max_over_db, 3.0);
    EXPECT_LE(fit.deviation.max_under_db, 1e-9);
    EXPECT_TRUE(all_in_left_half_plane(fit.weight.poles));
    EXPECT_TRUE(all_in_left_half_plane(fit.weight.zeros));
    EXPECT_GT(fit.weight.gain, 0);
    const lti::StateSpace sys = weight_state_space(fit);
    EXPECT_EQ(sys.num_states(), fit.order_den);
    const lti::TransferMatrixEvaluator eval(sys);
    const Eigen::VectorXd db = weight_magnitude_db(fit.weight, d.frequency_hz);
    for (Eigen::Index k = 0; k < d.frequency_hz.size(); k += 37)
      EXPECT_NEAR(20 * std::log10(std::abs(eval.at_frequency(d.frequency_hz(k))(0, 0))), db(k), 1e-8);
    const WeightFit thesis = fit_weight_thesis(d);
    EXPECT_GT(thesis.order_den, 10 * fit.order_den);
    std::cout << "lowest-order, noisy (sigma 0.4, seed " << seed << "): " << fit.order_num << " zeros, " << fit.order_den
              << " poles, under " << fit.deviation.max_under_db << " dB, over " << fit.deviation.max_over_db
              << " dB; thesis " << thesis.order_num << " zeros, " << thesis.order_den << " poles, under "
              << thesis.deviation.max_under_db << " dB, over " << thesis.deviation.max_over_db << " dB\n";
  }
}

// A tolerance the orders allowed cannot meet: the best fit at max_order, said so.
TEST(LowestOrderWeightFit, UnmetToleranceGivesTheBestAtTheHighestOrder) {
  const MagnitudeData d = synthetic_etfe(true_weight(), 0.4, 4);
  LowestOrderWeightFitOptions o;
  o.tol_db = 0.2;
  o.max_order = 2;
  const WeightFit fit = fit_weight_lowest_order(d, o);
  EXPECT_FALSE(fit.within_tolerance);
  EXPECT_EQ(fit.order_den, 2);
  EXPECT_GT(fit.deviation.max_over_db, 0.2);
  EXPECT_LE(fit.deviation.max_under_db, 1e-9);
  EXPECT_NE(fit.description.find("not met"), std::string::npos) << fit.description;
}

// fit_weight dispatches with the shared options; the JSON summary carries the contract's keys.
TEST(WeightFit, DispatchJsonAndImproperWeights) {
  const MagnitudeData d = synthetic_etfe(true_weight(), 0.4, 4);
  WeightFitOptions o;
  o.method = weight_fit_method_from_string("thesis");
  o.tol_db = 4;
  const WeightFit t = fit_weight(d, o);
  EXPECT_EQ(t.method, WeightFitMethod::Thesis);
  EXPECT_EQ(t.tol_db, 4);
  const nlohmann::json j = weight_fit_to_json(t);
  EXPECT_EQ(j["format"], "ambstudio.weights/1");
  EXPECT_EQ(j["method"], "thesis");
  EXPECT_EQ(j["order_num"], t.order_num);
  EXPECT_EQ(j["order_den"], t.order_den);
  EXPECT_EQ(j["poles"].size(), t.weight.poles.size());
  for (const char* key : {"max_under_db", "max_over_db", "max_envelope_error_db", "within_tolerance", "proper", "gain"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(weight_fit_method_from_string("lowest-order"), WeightFitMethod::LowestOrder);
  // An ETFE that rises to its last sample: the thesis fitter ends with more zeros than poles.
  const MagnitudeData rising = sampled({{-kTwoPi * 10, -kTwoPi * 100}, {-kTwoPi * 1000}, 1.0}, 1, 1e4, 200);
  WeightFit improper = fit_weight_thesis(rising);
  ASSERT_GT(improper.order_num, improper.order_den);
  EXPECT_FALSE(weight_fit_to_json(improper)["proper"].get<bool>());
  EXPECT_THROW(weight_state_space(improper), NumericalFailure);
}

// Every bad input is an InvalidInput naming what, where and what was expected.
TEST(WeightFit, BadInputsAreNamed) {
  const MagnitudeData d = sampled({{}, {-kTwoPi * 100}, 1.0}, 1, 1e3, 20);
  MagnitudeData decreasing = d;
  decreasing.frequency_hz(5) = decreasing.frequency_hz(4);
  EXPECT_NE(invalid_input_message([&] { fit_weight(decreasing, {}); }).find("sample 5: frequency_hz"), std::string::npos);
  MagnitudeData negative = d;
  negative.frequency_hz(0) = -1;
  EXPECT_NE(invalid_input_message([&] { fit_weight(negative, {}); }).find("sample 0: frequency_hz is -1, expected a finite number > 0"),
            std::string::npos);
  MagnitudeData nan_magnitude = d;
  nan_magnitude.magnitude(3) = std::nan("");
  EXPECT_NE(invalid_input_message([&] { fit_weight(nan_magnitude, {}); }).find("sample 3"), std::string::npos);
  MagnitudeData zero = d;
  zero.magnitude(7) = 0;
  EXPECT_NE(invalid_input_message([&] { fit_weight(zero, {}); }).find("magnitude is 0, expected a finite number > 0"),
            std::string::npos);
  MagnitudeData ragged = d;
  ragged.magnitude.conservativeResize(19);
  EXPECT_NE(invalid_input_message([&] { fit_weight(ragged, {}); }).find("differ in length (20 and 19)"), std::string::npos);
  MagnitudeData tiny = d;
  tiny.frequency_hz.conservativeResize(2), tiny.magnitude.conservativeResize(2);
  EXPECT_NE(invalid_input_message([&] { fit_weight(tiny, {}); }).find("at least 3 samples"), std::string::npos);
  for (const double tol : {0.0, -1.0, std::nan("")}) {
    WeightFitOptions o;
    o.tol_db = tol;
    EXPECT_NE(invalid_input_message([&] { fit_weight(d, o); }).find("tol_db"), std::string::npos);
  }
  WeightFitOptions few;
  few.peaks = 0;
  EXPECT_NE(invalid_input_message([&] { fit_weight(d, few); }).find("peaks: must be at least 1"), std::string::npos);
  for (const int order : {0, 21}) {
    WeightFitOptions o;
    o.max_order = order;
    EXPECT_NE(invalid_input_message([&] { fit_weight(d, o); }).find("max_order"), std::string::npos);
  }
  ThesisWeightFitOptions threshold;
  threshold.pole_threshold_db = -3;
  EXPECT_NE(invalid_input_message([&] { fit_weight_thesis(d, threshold); }).find("pole_threshold_db"), std::string::npos);
  EXPECT_EQ(invalid_input_message([] { weight_fit_method_from_string("vector-fitting"); }),
            "method: unknown weight fitter 'vector-fitting' (expected thesis or lowest-order)");
}

// ETFE files: magnitude or re/im columns; missing files, columns and bad rows are named.
TEST(MagnitudeData, FilesWithMagnitudeOrComplexColumnsAndTheirErrors) {
  const fs::path dir = scratch();
  const auto write = [&dir](const std::string& name, const std::string& text) {
    std::ofstream((dir / name).string()) << text;
    return (dir / name).string();
  };
  const MagnitudeData m = read_magnitude_data(write("m.csv", "# units: Hz,1\nfrequency_hz,magnitude\n1,2\n2,4\n4,1\n"));
  EXPECT_EQ(m.frequency_hz, (Eigen::VectorXd(3) << 1, 2, 4).finished());
  EXPECT_EQ(m.magnitude, (Eigen::VectorXd(3) << 2, 4, 1).finished());
  const MagnitudeData c = read_magnitude_data(write("c.csv", "frequency_hz,re,im,coherence\n1,3,4,1\n2,0,-2,1\n4,1,0,1\n"));
  EXPECT_EQ(c.magnitude, (Eigen::VectorXd(3) << 5, 2, 1).finished());
  const std::string missing = (dir / "nowhere.csv").string();
  EXPECT_NE(invalid_input_message([&] { read_magnitude_data(missing); }).find("nowhere.csv"), std::string::npos);
  const std::string no_f = write("no_f.csv", "f,magnitude\n1,2\n2,4\n4,1\n");
  EXPECT_NE(invalid_input_message([&] { read_magnitude_data(no_f); }).find("no column 'frequency_hz'"), std::string::npos);
  const std::string no_m = write("no_m.csv", "frequency_hz,re\n1,2\n2,4\n4,1\n");
  EXPECT_NE(invalid_input_message([&] { read_magnitude_data(no_m); }).find("no column 'magnitude', nor 're' and 'im'"),
            std::string::npos);
  const std::string unsorted = write("unsorted.csv", "frequency_hz,magnitude\n1,2\n4,4\n2,1\n");
  const std::string msg = invalid_input_message([&] { read_magnitude_data(unsorted); });
  EXPECT_NE(msg.find("unsorted.csv: sample 2: frequency_hz 2 does not increase"), std::string::npos) << msg;
  const std::string nan = write("nan.csv", "frequency_hz,magnitude\n1,2\n2,nan\n4,1\n");
  EXPECT_NE(invalid_input_message([&] { read_magnitude_data(nan); }).find("nan.csv"), std::string::npos);
  fs::remove_all(dir);
}

// The bundled example (resources/examples/additive_weight_etfe.csv) is this file's synthetic ETFE, seed 4.
TEST(MagnitudeData, BundledExampleIsTheSyntheticEtfe) {
  const MagnitudeData file = read_magnitude_data(std::string(AMBSTUDIO_SOURCE_DIR) + "/resources/examples/additive_weight_etfe.csv");
  const MagnitudeData made = synthetic_etfe(true_weight(), 0.4, 4);
  EXPECT_EQ(file.frequency_hz, made.frequency_hz);
  EXPECT_EQ(file.magnitude, made.magnitude);
}
