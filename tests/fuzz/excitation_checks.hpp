#pragma once
// Shared by the two excitation targets (inline spec and JSON file): the cost guard and the checks of a
// generated excitation.
#include <map>
#include <string>

#include "signals/excitation.hpp"

namespace ambstudio::fuzz {

/// The defaults the targets pass for duration and rate: 10 samples.
inline constexpr signals::Timing kExcitationDefaults{0.01, 1000};

/// excitation_from_spec accepts up to 2e9 samples, and a multisine costs lines × samples, so a spec that
/// asks for a long record would have the fuzzer measure memory and time rather than the parser. Such specs
/// (duration × rate above 1000 samples, read from `keys` as the parser reads them) are skipped.
bool affordable(const std::map<std::string, std::string>& keys);

/// A generated excitation has at least two samples, one or two channels, finite values that are not all
/// zero, a positive finite rate, finite frequency lines and a crest factor (peak/rms) of at least 1.
void check_excitation(const signals::Excitation& e);

}  // namespace ambstudio::fuzz
