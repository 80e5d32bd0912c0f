// Excitation spec files {"type": …, key: value, …} (signals/excitation_spec.hpp), read by path.
#include <nlohmann/json.hpp>
#include <string>

#include "excitation_checks.hpp"
#include "fuzz_support.hpp"
#include "signals/excitation_spec.hpp"

namespace {

// The keys as excitation_spec.cpp's parse_json_file reads them, for the cost guard only.
std::map<std::string, std::string> keys_of(const std::uint8_t* data, std::size_t size) {
  std::map<std::string, std::string> keys;
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);  // no throw: discarded
  if (!j.is_object()) return keys;
  for (const auto& [k, v] : j.items())
    if (v.is_string() || v.is_number()) keys[k] = v.is_string() ? v.get<std::string>() : v.dump();
  return keys;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (!ambstudio::fuzz::affordable(keys_of(data, size))) return -1;
  const ambstudio::fuzz::TempFile file(data, size, ".json");
  ambstudio::signals::Excitation e;
  if (ambstudio::fuzz::expect_documented(
          [&] { e = ambstudio::signals::excitation_from_spec(file.path(), ambstudio::fuzz::kExcitationDefaults, 7); }))
    ambstudio::fuzz::check_excitation(e);
  return 0;
}
