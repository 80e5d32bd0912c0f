#pragma once
// Excitation signals for identification and for probing the frequency-amplitude graph (reference
// sections 2.2.6, 3.2.2, 3.2.3, 5.1.1). Every generator takes amplitude (peak, SI units of the injection
// point), band, duration, rate and — where random — a seed; same options → same bits.
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace ambstudio::signals {

struct Excitation {
  Eigen::MatrixXd values;               ///< samples × channels (one channel, or x and y)
  double sample_rate_hz = 0;
  std::vector<double> frequencies_hz;   ///< excited lines (multisine, sweep steps); empty if broadband
  double crest_factor = 0;              ///< peak / rms of the first channel
  std::string description;              ///< what was generated, for reports
};

/// Longest excitation a generator makes (0.8 GB a channel): longer requests are refused before any allocation.
constexpr double kMaxExcitationSamples = 1e8;

/// Timing shared by all generators.
struct Timing {
  double duration = 1.0;     ///< seconds
  double rate_hz = 10000.0;  ///< samples per second
};

enum class MultisinePhases {
  Random,     ///< independent uniform phases (seeded)
  Schroeder,  ///< φ_k = −π k (k − 1)/K: low crest factor for a flat amplitude spectrum
};

struct MultisineOptions {
  double amplitude = 1.0;  ///< peak value of the signal
  double f0_hz = 1.0, f1_hz = 100.0;
  Timing timing;
  /// Line spacing; 0 = 1/duration so that the record holds an integer number of periods (leakage-free ETFE).
  double frequency_step_hz = 0.0;
  MultisinePhases phases = MultisinePhases::Random;
  std::uint64_t seed = 1;
};
Excitation multisine(const MultisineOptions& o);

enum class ChirpLaw { Linear, Logarithmic };
struct ChirpOptions {
  double amplitude = 1.0;
  double f0_hz = 1.0, f1_hz = 100.0;
  Timing timing;
  ChirpLaw law = ChirpLaw::Linear;
};
/// Continuous-phase swept sine with instantaneous frequency from f0 to f1 (MATLAB's chirp).
Excitation chirp(const ChirpOptions& o);

struct SteppedSweepOptions {
  double amplitude = 1.0;
  double f0_hz = 1.0, f1_hz = 100.0;
  Timing timing;
  /// Largest frequency increment between steps (the transients of figure 3.8 grow with it).
  double max_step_hz = 5.0;
};
/// Sine whose frequency rises in equal steps no larger than max_step_hz, each held for an equal dwell,
/// with continuous phase (no jump at a step).
Excitation stepped_sweep(const SteppedSweepOptions& o);

struct PrbsOptions {
  double amplitude = 1.0;
  int register_bits = 10;      ///< maximal-length sequence of period 2^bits − 1 (2 … 24)
  int samples_per_bit = 1;     ///< clock divider: band ≈ rate / samples_per_bit
  Timing timing;
  std::uint64_t seed = 1;      ///< initial register state (any seed; mapped to a non-zero state)
};
/// Pseudo-random binary sequence ±amplitude from a Fibonacci LFSR with primitive feedback taps.
Excitation prbs(const PrbsOptions& o);

enum class NoiseColour { White, Pink };
struct NoiseOptions {
  double amplitude = 1.0;      ///< peak value
  double f0_hz = 0.0, f1_hz = 0.0;  ///< band; f1 = 0 means up to the Nyquist frequency
  Timing timing;
  NoiseColour colour = NoiseColour::White;
  std::uint64_t seed = 1;
};
/// Gaussian noise with a flat (white) or 1/f (pink: equal power per octave) spectrum inside the band,
/// shaped exactly in the frequency domain.
Excitation band_limited_noise(const NoiseOptions& o);

struct RectangularOptions {
  double amplitude = 1.0;
  double frequency_hz = 10.0;
  Timing timing;
  /// Two channels with y a quarter period behind x: the rotor traces a square orbit.
  bool square_orbit = false;
};
Excitation rectangular(const RectangularOptions& o);

struct SpiralOptions {
  double amplitude = 1.0;      ///< final radius
  double frequency_hz = 5.0;   ///< revolutions per second (the reference's spiral test: ≤ 5 Hz)
  Timing timing;
};
/// Outward spiral x = r(t) cos 2πft, y = r(t) sin 2πft with r rising linearly from 0 to amplitude.
Excitation spiral(const SpiralOptions& o);

struct StepOptions {
  double amplitude = 1.0;
  double start_time = 0.0;  ///< seconds
  Timing timing;
};
Excitation step(const StepOptions& o);

/// peak / rms of a signal.
double crest_factor(const Eigen::VectorXd& x);

}  // namespace ambstudio::signals
