#pragma once
// Excitation specs of the command line (DESIGN.md, "Excitation specs"): a JSON file
// {"type": …, key: value, …} or the inline form TYPE:key=value,key=value, e.g.
//   sweep:amplitude=100e-6,f0=5,f1=600,duration=2
//   multisine:amplitude=50e-6,f0=5,f1=46,duration=1,seed=3,phases=schroeder
// Types and keys (SI units; amplitude is required, the rest have defaults):
//   sweep        amplitude f0 f1 duration rate step      (stepped sine, increments ≤ step Hz; default (f1−f0)/200)
//   chirp        amplitude f0 f1 duration rate law       (law = linear | log)
//   multisine    amplitude f0 f1 duration rate seed phases spacing   (phases = random | schroeder)
//   rectangular  amplitude frequency duration rate
//   square_orbit amplitude frequency duration rate       (two channels, x and y)
//   prbs         amplitude bits samples_per_bit duration rate seed
//   white, pink  amplitude f0 f1 duration rate seed
//   spiral       amplitude frequency duration rate       (two channels)
//   step         amplitude start duration rate
#include <string>

#include "signals/excitation.hpp"

namespace ambstudio::signals {

/// Builds the excitation; `defaults` supplies duration and rate, `default_seed` the seed of random types,
/// when the spec omits them. Throws InvalidInput naming the type, key and value for unknown types or
/// keys, malformed numbers and impossible values.
Excitation excitation_from_spec(const std::string& spec, const Timing& defaults, std::uint64_t default_seed = 1);

/// The size of the excitation a spec would make, without making it (for memory estimates before a run).
struct ExcitationShape {
  double samples = 0;  ///< duration × rate
  int channels = 1;
};
ExcitationShape excitation_shape(const std::string& spec, const Timing& defaults);

}  // namespace ambstudio::signals
