#include "signals/excitation.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "spectral/fft.hpp"

namespace ambstudio::signals {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMaxMultisineTerms = 5e9;

Eigen::Index sample_count(const Timing& t, const char* what) {
  require(std::isfinite(t.rate_hz) && t.rate_hz > 0, what, "rate must be a positive number of hertz");
  require(std::isfinite(t.duration) && t.duration > 0, what, "duration must be a positive number of seconds");
  const double n = std::round(t.duration * t.rate_hz);
  require(n >= 2 && n <= kMaxExcitationSamples, what,
          "duration × rate gives " + format_number(n) + " samples (" + format_number(n * 8 / 1e9, 3) +
              " GB a channel); need 2 … " + format_number(kMaxExcitationSamples));
  return static_cast<Eigen::Index>(n);
}

void check_amplitude(double a, const char* what) {
  require(std::isfinite(a) && a > 0, what, "amplitude must be positive");
}

void check_band(double f0, double f1, double rate, const char* what) {
  require(std::isfinite(f0) && std::isfinite(f1) && f0 >= 0 && f1 > f0, what, "need 0 <= f0 < f1");
  require(f1 <= rate / 2, what, "f1 must not exceed the Nyquist frequency (rate/2)");
}

Excitation finish(Eigen::MatrixXd v, double rate, std::string description) {
  Excitation e;
  e.values = std::move(v);
  e.sample_rate_hz = rate;
  e.crest_factor = crest_factor(e.values.col(0));
  e.description = std::move(description);
  return e;
}

void scale_to_peak(Eigen::VectorXd& x, double amplitude) {
  const double peak = x.cwiseAbs().maxCoeff();
  if (peak > 0) x *= amplitude / peak;
}

// Primitive feedback taps (1-based register positions) of maximal-length Fibonacci LFSRs.
const std::vector<int>& lfsr_taps(int bits) {
  static const std::vector<std::vector<int>> taps = {
      {},           {},           {2, 1},       {3, 2},       {4, 3},           {5, 3},       {6, 5},
      {7, 6},       {8, 6, 5, 4}, {9, 5},       {10, 7},      {11, 9},          {12, 6, 4, 1}, {13, 4, 3, 1},
      {14, 5, 3, 1}, {15, 14},    {16, 15, 13, 4}, {17, 14},  {18, 11},         {19, 6, 2, 1}, {20, 17},
      {21, 19},     {22, 21},     {23, 18},     {24, 23, 22, 17}};
  return taps[bits];
}

}  // namespace

double crest_factor(const Eigen::VectorXd& x) {
  // stableNorm: squaredNorm overflows beyond |x| ~ 1e154 and underflows below ~ 1e-162.
  const double rms = x.stableNorm() / std::sqrt(double(x.size()));
  return rms > 0 ? x.cwiseAbs().maxCoeff() / rms : 0.0;
}

Excitation multisine(const MultisineOptions& o) {
  const Eigen::Index N = sample_count(o.timing, "multisine");
  check_amplitude(o.amplitude, "multisine");
  check_band(o.f0_hz, o.f1_hz, o.timing.rate_hz, "multisine");
  const double df = o.frequency_step_hz > 0 ? o.frequency_step_hz : o.timing.rate_hz / double(N);
  require(std::isfinite(df) && df > 0, "multisine", "frequency step must be positive");
  require(df >= o.timing.rate_hz / double(N) * (1 - 1e-9), "multisine",
          "line spacing " + format_number(df) + " Hz is finer than the record resolves (1/duration = " +
              format_number(o.timing.rate_hz / double(N)) + " Hz)");
  // Each line is summed over the whole record: bound the work (≈ 1 ns a term) before starting.
  const double lines = std::floor(o.f1_hz / df) - std::ceil(o.f0_hz / df) + 1;
  require(lines * double(N) <= kMaxMultisineTerms, "multisine",
          format_number(lines) + " lines × " + format_number(double(N)) + " samples is more than " +
              format_number(kMaxMultisineTerms) + " terms (a minute of work); use a coarser spacing or a shorter record");
  std::vector<double> f;
  for (long k = std::max(1L, long(std::ceil(o.f0_hz / df - 1e-9))); k * df <= o.f1_hz * (1 + 1e-12); ++k)
    f.push_back(k * df);
  require(!f.empty(), "multisine", "no frequency line between f0 and f1 (band narrower than the line spacing)");
  const size_t K = f.size();
  std::vector<double> phase(K);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> uni(0.0, kTwoPi);
  for (size_t k = 0; k < K; ++k)
    phase[k] = o.phases == MultisinePhases::Schroeder ? -std::numbers::pi * double(k + 1) * double(k) / double(K)
                                                      : uni(rng);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(N);
  for (size_t k = 0; k < K; ++k) {
    const double w = kTwoPi * f[k] / o.timing.rate_hz;
    for (Eigen::Index n = 0; n < N; ++n) x(n) += std::cos(w * double(n) + phase[k]);
  }
  scale_to_peak(x, o.amplitude);
  std::ostringstream d;
  d << (o.phases == MultisinePhases::Schroeder ? "Schroeder" : "random") << "-phase multisine, " << K
    << " lines from " << f.front() << " to " << f.back() << " Hz";
  Excitation e = finish(x, o.timing.rate_hz, d.str());
  e.frequencies_hz = f;
  return e;
}

Excitation chirp(const ChirpOptions& o) {
  const Eigen::Index N = sample_count(o.timing, "chirp");
  check_amplitude(o.amplitude, "chirp");
  check_band(o.f0_hz, o.f1_hz, o.timing.rate_hz, "chirp");
  require(o.law == ChirpLaw::Linear || o.f0_hz > 0, "chirp", "a logarithmic chirp needs f0 > 0");
  const double T = o.timing.duration;
  Eigen::VectorXd x(N);
  for (Eigen::Index n = 0; n < N; ++n) {
    const double t = double(n) / o.timing.rate_hz;
    // Phase = 2π ∫ f(τ) dτ for f linear or exponential in time.
    const double ph = o.law == ChirpLaw::Linear
                          ? kTwoPi * (o.f0_hz * t + 0.5 * (o.f1_hz - o.f0_hz) / T * t * t)
                          : kTwoPi * o.f0_hz * T / std::log(o.f1_hz / o.f0_hz) *
                                (std::pow(o.f1_hz / o.f0_hz, t / T) - 1.0);
    x(n) = o.amplitude * std::sin(ph);
  }
  std::ostringstream d;
  d << (o.law == ChirpLaw::Linear ? "linear" : "logarithmic") << " chirp " << o.f0_hz << " to " << o.f1_hz << " Hz";
  return finish(x, o.timing.rate_hz, d.str());
}

Excitation stepped_sweep(const SteppedSweepOptions& o) {
  const Eigen::Index N = sample_count(o.timing, "stepped sweep");
  check_amplitude(o.amplitude, "stepped sweep");
  check_band(o.f0_hz, o.f1_hz, o.timing.rate_hz, "stepped sweep");
  require(o.max_step_hz > 0, "stepped sweep", "max_step_hz must be positive");
  // Compared as a double: a tiny max_step_hz gives a count beyond int.
  const double steps_needed = std::ceil((o.f1_hz - o.f0_hz) / o.max_step_hz - 1e-12) + 1;
  require(steps_needed <= double(N), "stepped sweep", "fewer samples than frequency steps");
  const int steps = static_cast<int>(steps_needed);
  std::vector<double> f(steps);
  for (int s = 0; s < steps; ++s) f[s] = steps == 1 ? o.f0_hz : o.f0_hz + (o.f1_hz - o.f0_hz) * s / (steps - 1);
  Eigen::VectorXd x(N);
  double phase = 0.0;
  for (Eigen::Index n = 0; n < N; ++n) {
    const int s = std::min<int>(steps - 1, static_cast<int>(n * steps / N));
    x(n) = o.amplitude * std::sin(phase);
    phase = std::fmod(phase + kTwoPi * f[s] / o.timing.rate_hz, kTwoPi);
  }
  std::ostringstream d;
  d << "stepped sine sweep, " << steps << " steps from " << o.f0_hz << " to " << o.f1_hz << " Hz";
  Excitation e = finish(x, o.timing.rate_hz, d.str());
  e.frequencies_hz = f;
  return e;
}

Excitation prbs(const PrbsOptions& o) {
  const Eigen::Index N = sample_count(o.timing, "prbs");
  check_amplitude(o.amplitude, "prbs");
  require(o.register_bits >= 2 && o.register_bits <= 24, "prbs", "register_bits must lie in 2 … 24");
  require(o.samples_per_bit >= 1, "prbs", "samples_per_bit must be at least 1");
  const auto& taps = lfsr_taps(o.register_bits);
  const std::uint32_t mask = (1u << o.register_bits) - 1u;
  std::uint32_t reg = static_cast<std::uint32_t>(o.seed % mask) + 1u;  // any non-zero state
  Eigen::VectorXd x(N);
  int bit = 0;
  for (Eigen::Index n = 0; n < N; ++n) {
    if (n % o.samples_per_bit == 0) {
      std::uint32_t fb = 0;
      for (int t : taps) fb ^= (reg >> (o.register_bits - t)) & 1u;  // tap t of x^n + … reads bit n − t
      bit = static_cast<int>(reg & 1u);
      reg = ((reg >> 1) | (fb << (o.register_bits - 1))) & mask;
    }
    x(n) = bit ? o.amplitude : -o.amplitude;
  }
  std::ostringstream d;
  d << "PRBS, " << o.register_bits << "-bit register (period " << mask << " bits), " << o.samples_per_bit
    << " samples per bit";
  return finish(x, o.timing.rate_hz, d.str());
}

Excitation band_limited_noise(const NoiseOptions& o) {
  const Eigen::Index N = sample_count(o.timing, "noise");
  check_amplitude(o.amplitude, "noise");
  const double f1 = o.f1_hz > 0 ? o.f1_hz : o.timing.rate_hz / 2;
  check_band(o.f0_hz, f1, o.timing.rate_hz, "noise");
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> g;
  Eigen::VectorXd w(N);
  for (Eigen::Index n = 0; n < N; ++n) w(n) = g(rng);
  Eigen::VectorXcd X = spectral::fft_real(w);
  for (Eigen::Index k = 0; k < X.size(); ++k) {
    const double f = k * o.timing.rate_hz / double(N);
    if (f < o.f0_hz || f > f1 || k == 0)
      X(k) = 0.0;
    else if (o.colour == NoiseColour::Pink)
      X(k) /= std::sqrt(f);  // power ∝ 1/f: equal power per octave
  }
  Eigen::VectorXd x = spectral::inverse_fft_real(X, N);
  require(x.cwiseAbs().maxCoeff() > 0, "noise", "the band contains no frequency bin; lengthen the record");
  scale_to_peak(x, o.amplitude);
  std::ostringstream d;
  d << (o.colour == NoiseColour::Pink ? "pink" : "white") << " Gaussian noise, band " << o.f0_hz << " to " << f1
    << " Hz, seed " << o.seed;
  return finish(x, o.timing.rate_hz, d.str());
}

Excitation rectangular(const RectangularOptions& o) {
  const Eigen::Index N = sample_count(o.timing, "rectangular");
  check_amplitude(o.amplitude, "rectangular");
  require(o.frequency_hz > 0 && o.frequency_hz <= o.timing.rate_hz / 2, "rectangular",
          "frequency must lie in (0, rate/2]");
  Eigen::MatrixXd x(N, o.square_orbit ? 2 : 1);
  auto square = [&](double cycles) { return std::fmod(cycles, 1.0) < 0.5 ? o.amplitude : -o.amplitude; };
  for (Eigen::Index n = 0; n < N; ++n) {
    const double c = o.frequency_hz * double(n) / o.timing.rate_hz;
    x(n, 0) = square(c);
    if (o.square_orbit) x(n, 1) = square(c + 0.75);  // a quarter period behind
  }
  std::ostringstream d;
  d << (o.square_orbit ? "square orbit" : "rectangular wave") << " at " << o.frequency_hz << " Hz";
  return finish(x, o.timing.rate_hz, d.str());
}

Excitation spiral(const SpiralOptions& o) {
  const Eigen::Index N = sample_count(o.timing, "spiral");
  check_amplitude(o.amplitude, "spiral");
  require(o.frequency_hz > 0 && o.frequency_hz < o.timing.rate_hz / 2, "spiral", "frequency must lie in (0, rate/2)");
  Eigen::MatrixXd x(N, 2);
  for (Eigen::Index n = 0; n < N; ++n) {
    const double t = double(n) / o.timing.rate_hz, r = o.amplitude * double(n) / double(N - 1);
    x(n, 0) = r * std::cos(kTwoPi * o.frequency_hz * t);
    x(n, 1) = r * std::sin(kTwoPi * o.frequency_hz * t);
  }
  std::ostringstream d;
  d << "outward spiral to radius " << o.amplitude << " at " << o.frequency_hz << " Hz";
  return finish(x, o.timing.rate_hz, d.str());
}

Excitation step(const StepOptions& o) {
  const Eigen::Index N = sample_count(o.timing, "step");
  require(std::isfinite(o.amplitude) && o.amplitude != 0, "step", "amplitude must be non-zero");
  // The last sample is at (N - 1)/rate: a later start would give a record of zeros.
  require(o.start_time >= 0 && o.start_time <= double(N - 1) / o.timing.rate_hz, "step",
          "start time must lie inside the record");
  Eigen::VectorXd x(N);
  for (Eigen::Index n = 0; n < N; ++n) x(n) = double(n) / o.timing.rate_hz >= o.start_time ? o.amplitude : 0.0;
  return finish(x, o.timing.rate_hz, "step of " + std::to_string(o.amplitude) + " at t = " + std::to_string(o.start_time) + " s");
}

}  // namespace ambstudio::signals
