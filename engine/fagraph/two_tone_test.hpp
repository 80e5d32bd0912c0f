#pragma once
// The two-tone test of reference section 5.1.1 (figure 5.4): two sinusoids in, the y response's spectrum out.
// A linear system answers at f1 and f2 only; a nonlinear one also at a·f1 ± b·f2 (harmonics, intermodulation)
// and, in region C, at a subharmonic oscillation of its own.
#include <cstdint>
#include <vector>

#include "amb/simulator.hpp"
#include "amb/system_parameters.hpp"
#include "fagraph/excitation_evaluation.hpp"

namespace ambstudio::fagraph {

struct TwoToneOptions {
  double tone_amplitude = 0;  ///< peak of each sine, SI units of the point (the sum peaks at twice it)
  double f1_hz = 30, f2_hz = 50;
  amb::InjectionPoint point = amb::InjectionPoint::Reference;
  amb::InjectionAxis axis = amb::InjectionAxis::Y;
  double settle_s = 0.3;      ///< simulated before the analysed record (the loop settling, the tones' start)
  double record_s = 1.0;      ///< analysed record: whole periods of both tones put them on exact bins
  double record_rate_hz = 10000;
  int order = 3;              ///< combinations |a| + |b| ≤ order are listed
  std::uint64_t seed = 1;
  jobs::CancellationToken cancel;
};

struct ToneLine {
  int a = 0, b = 0;           ///< the line at |a·f1 + b·f2|
  double frequency_hz = 0;
  double amplitude_m = 0;     ///< of y at that bin
};

struct TwoToneResult {
  AmplitudeSpectrum y_spectrum;   ///< of y over the record, its mean removed
  double input_power = 0;         ///< Σ over the bins of f1 and f2 of (amplitude²/2)
  double total_power = 0;         ///< over all bins above DC
  /// (total − input)/total: the share of the response's power anywhere but at the two input tones; near zero
  /// for LTI behaviour, whatever the mechanism beyond it.
  double nonlinear_fraction = 0;
  std::vector<ToneLine> lines;    ///< harmonics and intermodulation products up to `order`
  bool levitated = true;
};

/// Throws InvalidInput naming the field (tone_amplitude, f1, f2: finite, > 0, distinct, below the Nyquist
/// frequency; record: holding whole periods of both tones), NumericalFailure if the run fails.
TwoToneResult two_tone_test(const amb::SystemParameters& system, const TwoToneOptions& options);

}  // namespace ambstudio::fagraph
