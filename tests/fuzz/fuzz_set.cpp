// --set KEY=VALUE overrides (amb/system_parameters.hpp): each line of the input is one --set argument,
// parsed by parse_override and applied to a bundled system by load_system, as `simulate --set` does.
#include <map>
#include <string>

#include "fuzz_support.hpp"

namespace {

using ambstudio::fuzz::finding;

std::map<std::string, std::string> parse_lines(const std::string& text) {
  std::map<std::string, std::string> overrides;
  for (std::size_t b = 0; b <= text.size();) {
    const std::size_t e = std::min(text.find('\n', b), text.size());
    const std::string line = text.substr(b, e - b);
    const auto [key, value] = ambstudio::amb::parse_override(line);
    // parse_override splits at the first '=' and refuses an empty key or value.
    if (key.empty() || value.empty() || key.find('=') != std::string::npos || key + "=" + value != line)
      finding("parse_override split '" + line + "' into '" + key + "' and '" + value + "'");
    overrides[key] = value;
    b = e + 1;
  }
  return overrides;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ambstudio::amb::SystemParameters p;
  if (ambstudio::fuzz::expect_documented([&] { p = ambstudio::amb::load_system("sensed", parse_lines(text)); }))
    ambstudio::fuzz::check_system(p);
  return 0;
}
