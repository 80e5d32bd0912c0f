#include "validate/parameter_variation.hpp"

#include <charconv>
#include <cmath>

#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "jobs/cancellation.hpp"

namespace ambstudio::validate {
namespace {

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// The system key a --vary key names: a number key, or the reference's K_P, K_I, K_D.
std::string system_key(const std::string& key, const std::string& where) {
  if (key == "K_P") return "kp";
  if (key == "K_I") return "ki";
  if (key == "K_D") return "kd";
  std::string known;
  for (const auto& info : amb::parameter_catalogue()) {
    if (info.is_switch) continue;
    if (info.key == key) return key;
    known += known.empty() ? "" : ", ";
    known += info.key;
  }
  throw InvalidInput(where + ": unknown parameter '" + key + "' (expected K_P, K_I, K_D or a number key of the system: " +
                     known + ")");
}

ParameterVariation parse_item(const std::string& item, std::size_t index) {
  std::string where = "--vary item ";
  where += std::to_string(index + 1);
  where += " '" + item + "'";
  const auto eq = item.find('=');
  require(eq != std::string::npos, where, "expected KEY=±P% (e.g. kd=±50%)");
  ParameterVariation v;
  v.key = system_key(trimmed(item.substr(0, eq)), where);
  std::string range = trimmed(item.substr(eq + 1));
  const std::string plus_minus = "\u00b1";
  std::size_t start = range.rfind(plus_minus, 0) == 0 ? plus_minus.size() : range.rfind("+-", 0) == 0 ? 2 : 0;
  require(start > 0 && range.size() > start + 1 && range.back() == '%', where,
          "expected ±P% or +-P% after '=' (e.g. ±50%), got '" + range + "'");
  const std::string number = range.substr(start, range.size() - start - 1);
  double percent = 0;
  const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), percent);
  require(error == std::errc() && end == number.data() + number.size() && std::isfinite(percent), where,
          "'" + number + "' is not a number of percent");
  require(percent > 0 && percent < 100, where,
          "P must lie strictly between 0 and 100 % (a parameter varied by 100 % or more can reach zero or change "
          "sign), got " + number + " %");
  v.relative = percent / 100;
  return v;
}

}  // namespace

std::vector<ParameterVariation> parse_variations(const std::string& text) {
  std::vector<ParameterVariation> vary;
  std::size_t start = 0;
  for (std::size_t index = 0;; ++index) {
    const auto comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    ParameterVariation v = parse_item(item, index);
    for (const auto& earlier : vary)
      require(earlier.key != v.key, "--vary item " + std::to_string(index + 1) + " '" + item + "'",
              "parameter '" + v.key + "' is varied twice");
    vary.push_back(std::move(v));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return vary;
}

double trial_uniform(std::uint64_t trial_seed, std::uint64_t j) {
  return double(jobs::task_seed(trial_seed, j) >> 11) * 0x1.0p-53;
}

}  // namespace ambstudio::validate
