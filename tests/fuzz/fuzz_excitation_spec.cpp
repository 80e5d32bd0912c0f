// Inline excitation specs TYPE:key=value,… (signals/excitation_spec.hpp), as given on the command line.
#include <string>

#include "excitation_checks.hpp"
#include "fuzz_support.hpp"
#include "signals/excitation_spec.hpp"

namespace {

// The keys as excitation_spec.cpp's parse_inline splits them, for the cost guard only.
std::map<std::string, std::string> keys_of(const std::string& spec) {
  std::map<std::string, std::string> keys;
  const auto colon = spec.find(':');
  if (colon == std::string::npos) return keys;
  for (std::size_t b = colon + 1; b <= spec.size();) {
    const std::size_t e = std::min(spec.find(',', b), spec.size());
    const std::string item = spec.substr(b, e - b);
    const auto eq = item.find('=');
    if (eq != std::string::npos) keys.emplace(item.substr(0, eq), item.substr(eq + 1));
    b = e + 1;
  }
  return keys;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string spec(reinterpret_cast<const char*>(data), size);
  // A spec ending in ".json" names a file; that form has its own target.
  if (spec.ends_with(".json") || !ambstudio::fuzz::affordable(keys_of(spec))) return -1;
  ambstudio::signals::Excitation e;
  if (ambstudio::fuzz::expect_documented(
          [&] { e = ambstudio::signals::excitation_from_spec(spec, ambstudio::fuzz::kExcitationDefaults, 7); }))
    ambstudio::fuzz::check_excitation(e);
  return 0;
}
