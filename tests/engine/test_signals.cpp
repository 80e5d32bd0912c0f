// Excitation generators: line spectra, crest factors, LFSR periods, colour of noise, orbit geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "invalid_input.hpp"
#include "signals/excitation.hpp"
#include "signals/excitation_spec.hpp"

#include <filesystem>
#include <fstream>
#include "spectral/fft.hpp"

using namespace ambstudio;
using namespace ambstudio::signals;

TEST(Multisine, EnergyOnlyOnTheRequestedLinesAndPeakIsAmplitude) {
  MultisineOptions o{.amplitude = 50e-6, .f0_hz = 5, .f1_hz = 46, .timing = {1.0, 1000.0}, .seed = 3};
  const Excitation e = multisine(o);
  ASSERT_EQ(e.frequencies_hz.size(), 42u);  // 5, 6, …, 46 Hz at 1 Hz spacing (1 s record)
  EXPECT_NEAR(e.values.cwiseAbs().maxCoeff(), 50e-6, 1e-18);
  const Eigen::VectorXcd X = spectral::fft_real(e.values.col(0));
  double in_band = 0, out_band = 0;
  for (Eigen::Index k = 0; k < X.size(); ++k) (k >= 5 && k <= 46 ? in_band : out_band) += std::norm(X(k));
  EXPECT_LT(out_band, 1e-20 * in_band);
}

TEST(Multisine, SchroederCrestFactorWellBelowRandomPhaseOnAverage) {
  double random_mean = 0;
  const int trials = 20;
  for (int s = 0; s < trials; ++s) {
    MultisineOptions o{.f0_hz = 1, .f1_hz = 100, .timing = {1.0, 2000.0}, .seed = std::uint64_t(s + 1)};
    random_mean += multisine(o).crest_factor / trials;
  }
  MultisineOptions o{.f0_hz = 1, .f1_hz = 100, .timing = {1.0, 2000.0}, .phases = MultisinePhases::Schroeder};
  const double schroeder = multisine(o).crest_factor;
  EXPECT_LT(schroeder, 2.0);  // Schroeder (1970): ≈ 1.7 for a flat spectrum of many lines
  EXPECT_LT(schroeder, 0.7 * random_mean) << "random-phase mean " << random_mean;
}

TEST(Prbs, MaximalLengthPeriodForEveryRegisterSize) {
  for (int bits = 2; bits <= 16; ++bits) {
    const int period = (1 << bits) - 1;
    PrbsOptions o{.register_bits = bits, .timing = {double(2 * period), 1.0}, .seed = 7};
    const Eigen::VectorXd x = prbs(o).values.col(0);
    // Periodic with 2^n − 1 and with no shorter period dividing it; balanced: one more +1 than −1.
    for (int n = 0; n < period; ++n) ASSERT_EQ(x(n), x(n + period)) << bits;
    for (int d = 1; d < period; ++d) {
      if (period % d) continue;
      bool same = true;
      for (int n = 0; n + d < period && same; ++n) same = x(n) == x(n + d);
      EXPECT_FALSE(same) << "bits " << bits << " has period " << d;
    }
    EXPECT_EQ(x.head(period).sum(), 1.0) << bits;
  }
}

TEST(Chirp, InstantaneousFrequencyFollowsTheLaw) {
  // Zero crossings of a linear chirp 10 → 110 Hz over 2 s: 2·∫f dt = 2·(10·2 + 100) = 240.
  ChirpOptions o{.f0_hz = 10, .f1_hz = 110, .timing = {2.0, 20000.0}};
  const Eigen::VectorXd x = chirp(o).values.col(0);
  int crossings = 0;
  for (Eigen::Index n = 1; n < x.size(); ++n) crossings += (x(n - 1) < 0) != (x(n) < 0);
  EXPECT_NEAR(crossings, 240, 2);
  o.law = ChirpLaw::Logarithmic;  // ∫ f0 (f1/f0)^{t/T} dt = f0 T (r − 1)/ln r
  const Eigen::VectorXd y = chirp(o).values.col(0);
  crossings = 0;
  for (Eigen::Index n = 1; n < y.size(); ++n) crossings += (y(n - 1) < 0) != (y(n) < 0);
  EXPECT_NEAR(crossings, 2 * 10 * 2.0 * 10.0 / std::log(11.0), 2);
}

TEST(SteppedSweep, IncrementsAreBoundedAndPhaseContinuous) {
  SteppedSweepOptions o{.f0_hz = 5, .f1_hz = 600, .timing = {2.0, 20000.0}, .max_step_hz = 7.0};
  const Excitation e = stepped_sweep(o);
  for (size_t k = 1; k < e.frequencies_hz.size(); ++k) EXPECT_LE(e.frequencies_hz[k] - e.frequencies_hz[k - 1], 7.0 + 1e-9);
  EXPECT_DOUBLE_EQ(e.frequencies_hz.back(), 600.0);
  // No jumps: consecutive samples differ by at most amplitude·2π·f_max/rate.
  const Eigen::VectorXd x = e.values.col(0);
  double jump = 0;
  for (Eigen::Index n = 1; n < x.size(); ++n) jump = std::max(jump, std::abs(x(n) - x(n - 1)));
  EXPECT_LE(jump, 2 * std::numbers::pi * 600 / 20000.0 + 1e-12);
}

TEST(Noise, PinkHasEqualPowerPerOctaveWhiteHasEqualPowerPerHertz) {
  auto octave_power = [](const Eigen::VectorXd& x, double rate, double f) {
    const Eigen::VectorXcd X = spectral::fft_real(x);
    double p = 0;
    for (Eigen::Index k = 0; k < X.size(); ++k) {
      const double fk = k * rate / x.size();
      if (fk >= f && fk < 2 * f) p += std::norm(X(k));
    }
    return p;
  };
  NoiseOptions o{.f0_hz = 1, .f1_hz = 4000, .timing = {8.0, 10000.0}, .colour = NoiseColour::Pink, .seed = 9};
  const Eigen::VectorXd pink = band_limited_noise(o).values.col(0);
  EXPECT_NEAR(octave_power(pink, 1e4, 100) / octave_power(pink, 1e4, 1000), 1.0, 0.15);
  o.colour = NoiseColour::White;
  const Eigen::VectorXd white = band_limited_noise(o).values.col(0);
  EXPECT_NEAR(octave_power(white, 1e4, 1000) / octave_power(white, 1e4, 100), 10.0, 1.0);
  // Same seed, same bits.
  EXPECT_TRUE(band_limited_noise(o).values == white);
}

TEST(Rectangular, SquareOrbitVisitsFourCorners) {
  RectangularOptions o{.amplitude = 1e-4, .frequency_hz = 10, .timing = {0.1, 1000.0}, .square_orbit = true};
  const Eigen::MatrixXd x = rectangular(o).values;
  int corners[4] = {0, 0, 0, 0};
  for (Eigen::Index n = 0; n < x.rows(); ++n) corners[(x(n, 0) > 0) * 2 + (x(n, 1) > 0)]++;
  for (int c : corners) EXPECT_EQ(c, 25);  // a quarter period in each quadrant
}

TEST(Spiral, RadiusGrowsLinearly) {
  SpiralOptions o{.amplitude = 2e-4, .frequency_hz = 5, .timing = {1.0, 1000.0}};
  const Eigen::MatrixXd x = spiral(o).values;
  EXPECT_NEAR(x.row(999).norm(), 2e-4, 1e-18);
  EXPECT_NEAR(x.row(500).norm(), 1e-4, 1e-6);
}

TEST(Excitation, BadOptionsAreRejected) {
  EXPECT_THROW(multisine({.amplitude = -1}), InvalidInput);
  EXPECT_THROW(multisine({.f0_hz = 10, .f1_hz = 5}), InvalidInput);
  EXPECT_THROW(multisine({.f1_hz = 6000, .timing = {1.0, 10000.0}}), InvalidInput);  // above Nyquist
  EXPECT_THROW(chirp({.timing = {0.0, 1000.0}}), InvalidInput);
  EXPECT_THROW(prbs({.register_bits = 30}), InvalidInput);
  EXPECT_THROW(stepped_sweep({.max_step_hz = 0}), InvalidInput);
  EXPECT_THROW(step({.start_time = 5.0}), InvalidInput);
  EXPECT_THROW(band_limited_noise({.timing = {1.0, std::nan("")}}), InvalidInput);
}

// DESIGN.md excitation specs: inline and JSON forms build the same signal as the options structs.
TEST(ExcitationSpec, InlineAndJsonFormsMatchTheGenerators) {
  const Timing defaults{0.5, 10000.0};
  const Excitation a = excitation_from_spec("multisine:amplitude=50e-6,f0=5,f1=46,duration=1,seed=3", defaults);
  const Excitation b = multisine({.amplitude = 50e-6, .f0_hz = 5, .f1_hz = 46, .timing = {1.0, 10000.0}, .seed = 3});
  EXPECT_TRUE(a.values == b.values);
  const Excitation sw = excitation_from_spec("sweep:amplitude=100e-6,f0=5,f1=600,duration=2", defaults);
  EXPECT_EQ(sw.values.rows(), 20000);
  EXPECT_DOUBLE_EQ(sw.frequencies_hz.back(), 600.0);
  EXPECT_EQ(excitation_from_spec("square_orbit:amplitude=1e-5,frequency=20", defaults).values.cols(), 2);
  const auto path = std::filesystem::temp_directory_path() / ("ambstudio_exc_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << R"({"type": "multisine", "amplitude": 5e-5, "f0": 5, "f1": 46, "duration": 1, "seed": 3})";
  EXPECT_TRUE(excitation_from_spec(path.string(), defaults).values == b.values);
  std::filesystem::remove(path);
}

TEST(ExcitationSpec, BadSpecsNameTypeKeyAndValue) {
  const Timing d{1.0, 1000.0};
  auto error = [&](const std::string& spec) {
    return ambstudio::testing::invalid_input_message([&] { excitation_from_spec(spec, d); });
  };
  EXPECT_NE(error("wobble:amplitude=1").find("unknown excitation type 'wobble'"), std::string::npos);
  EXPECT_NE(error("sweep:amplitude=1,colour=red").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(error("sweep:f0=1").find("key 'amplitude' is required"), std::string::npos);
  EXPECT_NE(error("sweep:amplitude=1e-4x").find("'1e-4x' is not a finite number"), std::string::npos);
  EXPECT_NE(error("sweep:amplitude").find("expected key=value"), std::string::npos);
  EXPECT_NE(error("multisine:amplitude=1,phases=wild").find("'wild' is not one of"), std::string::npos);
  EXPECT_NE(error("prbs:amplitude=1,bits=7.5").find("must be an integer"), std::string::npos);
  EXPECT_NE(error("chirp:amplitude=1,f1=900").find("Nyquist"), std::string::npos);
  EXPECT_NE(error("/nonexistent/exc.json").find("does not exist"), std::string::npos);
}
