#include "excitation_checks.hpp"

#include <charconv>
#include <cmath>

#include "fuzz_support.hpp"

namespace ambstudio::fuzz {
namespace {

// The value of `key` as excitation_spec.cpp parses numbers; `fallback` if absent or not a number (the
// parser then refuses the spec before generating anything).
double number_or(const std::map<std::string, std::string>& keys, const std::string& key, double fallback) {
  const auto it = keys.find(key);
  if (it == keys.end()) return fallback;
  double v = 0;
  const std::string& t = it->second;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && ptr == t.data() + t.size() ? v : fallback;
}

}  // namespace

bool affordable(const std::map<std::string, std::string>& keys) {
  const double samples =
      number_or(keys, "duration", kExcitationDefaults.duration) * number_or(keys, "rate", kExcitationDefaults.rate_hz);
  return !(std::abs(samples) > 1000);  // NaN passes: the parser refuses it
}

void check_excitation(const signals::Excitation& e) {
  if (e.values.rows() < 2 || e.values.cols() < 1 || e.values.cols() > 2)
    finding("excitation of " + std::to_string(e.values.rows()) + " x " + std::to_string(e.values.cols()) + " samples");
  if (!e.values.allFinite()) finding("excitation with a non-finite sample");
  if (e.values.cwiseAbs().maxCoeff() == 0) finding("excitation that is zero throughout: " + e.description);
  if (!std::isfinite(e.sample_rate_hz) || e.sample_rate_hz <= 0) finding("excitation without a positive finite rate");
  for (double f : e.frequencies_hz) check_finite(f, "a frequency line");
  if (!(e.crest_factor >= 1 - 1e-9))
    finding("crest factor " + std::to_string(e.crest_factor) + " (peak/rms is at least 1): " + e.description);
}

}  // namespace ambstudio::fuzz
