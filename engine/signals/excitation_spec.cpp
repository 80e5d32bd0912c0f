#include "signals/excitation_spec.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/json_text.hpp"

namespace ambstudio::signals {
namespace {

using Keys = std::map<std::string, std::string>;

const std::map<std::string, std::set<std::string>>& allowed_keys() {
  static const std::map<std::string, std::set<std::string>> k = {
      {"sweep", {"amplitude", "f0", "f1", "duration", "rate", "step"}},
      {"chirp", {"amplitude", "f0", "f1", "duration", "rate", "law"}},
      {"multisine", {"amplitude", "f0", "f1", "duration", "rate", "seed", "phases", "spacing"}},
      {"rectangular", {"amplitude", "frequency", "duration", "rate"}},
      {"square_orbit", {"amplitude", "frequency", "duration", "rate"}},
      {"prbs", {"amplitude", "bits", "samples_per_bit", "duration", "rate", "seed"}},
      {"white", {"amplitude", "f0", "f1", "duration", "rate", "seed"}},
      {"pink", {"amplitude", "f0", "f1", "duration", "rate", "seed"}},
      {"spiral", {"amplitude", "frequency", "duration", "rate"}},
      {"step", {"amplitude", "start", "duration", "rate"}},
  };
  return k;
}

std::string join(const std::set<std::string>& s) {
  std::string r;
  for (const auto& x : s) r += (r.empty() ? "" : ", ") + x;
  return r;
}

// The spec's values, read as numbers or words on demand, with errors that name type and key.
class Spec {
 public:
  Spec(std::string type, Keys keys, std::string where) : type_(std::move(type)), keys_(std::move(keys)), where_(std::move(where)) {
    const auto it = allowed_keys().find(type_);
    if (it == allowed_keys().end()) {
      std::set<std::string> types;
      for (const auto& [t, _] : allowed_keys()) types.insert(t);
      throw InvalidInput(where_ + ": unknown excitation type '" + type_ + "' (expected " + join(types) + ")");
    }
    for (const auto& [k, v] : keys_)
      require(it->second.count(k), where_ + ": excitation '" + type_ + "'",
              "unknown key '" + k + "' (expected " + join(it->second) + ")");
  }
  double number(const std::string& key, double fallback) const {
    const auto it = keys_.find(key);
    return it == keys_.end() ? fallback : parse(key, it->second);
  }
  int integer(const std::string& key, int fallback) const {
    const double v = number(key, fallback);
    require(v == std::floor(v) && std::abs(v) < 1e9, where_ + ": excitation '" + type_ + "' key '" + key + "'",
            "must be an integer");
    return static_cast<int>(v);
  }
  double required(const std::string& key) const {
    require(keys_.count(key), where_ + ": excitation '" + type_ + "'", "key '" + key + "' is required");
    return number(key, 0.0);
  }
  std::string word(const std::string& key, const std::string& fallback, const std::set<std::string>& choices) const {
    const auto it = keys_.find(key);
    const std::string v = it == keys_.end() ? fallback : it->second;
    require(choices.count(v), where_ + ": excitation '" + type_ + "' key '" + key + "'",
            "'" + v + "' is not one of " + join(choices));
    return v;
  }
  const std::string& type() const { return type_; }

 private:
  double parse(const std::string& key, const std::string& text) const {
    double v = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    require(ec == std::errc() && ptr == text.data() + text.size() && std::isfinite(v),
            where_ + ": excitation '" + type_ + "' key '" + key + "'", "'" + text + "' is not a finite number");
    return v;
  }
  std::string type_;
  Keys keys_;
  std::string where_;
};

Spec parse_inline(const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string type = spec.substr(0, colon);
  Keys keys;
  if (colon != std::string::npos) {
    size_t start = colon + 1;
    while (start <= spec.size()) {
      const size_t comma = std::min(spec.find(',', start), spec.size());
      const std::string item = spec.substr(start, comma - start);
      const auto eq = item.find('=');
      require(eq != std::string::npos && eq > 0, "excitation spec '" + spec + "'",
              "expected key=value, got '" + item + "'");
      require(!keys.count(item.substr(0, eq)), "excitation spec '" + spec + "'", "key '" + item.substr(0, eq) + "' given twice");
      keys[item.substr(0, eq)] = item.substr(eq + 1);
      start = comma + 1;
    }
  }
  return Spec(type, keys, "excitation spec '" + spec + "'");
}

Spec parse_json_file(const std::string& path) {
  const nlohmann::json j = io::parse_json_text(io::read_text_file(path), path);
  require(j.is_object() && j.contains("type") && j["type"].is_string(), path, "expected an object with a string field 'type'");
  Keys keys;
  for (const auto& [k, v] : j.items()) {
    if (k == "type") continue;
    require(v.is_number() || v.is_string(), path + ": field '" + k + "'", "expected a number or a string");
    keys[k] = v.is_string() ? v.get<std::string>() : io::format_lossless(v.get<double>());
  }
  return Spec(j["type"].get<std::string>(), keys, path);
}

Spec parse_spec(const std::string& text) {
  const bool is_file = text.size() > 5 && text.substr(text.size() - 5) == ".json";
  std::error_code error;  // the error_code form: a symlink loop is reported by read_text_file
  if (is_file) require(std::filesystem::exists(text, error) || error, text, "excitation file does not exist");
  return is_file ? parse_json_file(text) : parse_inline(text);
}

Timing timing_of(const Spec& s, const Timing& defaults) {
  return {s.number("duration", defaults.duration), s.number("rate", defaults.rate_hz)};
}

}  // namespace

ExcitationShape excitation_shape(const std::string& text, const Timing& defaults) {
  const Spec s = parse_spec(text);
  const Timing t = timing_of(s, defaults);
  return {t.duration * t.rate_hz, s.type() == "square_orbit" || s.type() == "spiral" ? 2 : 1};
}

Excitation excitation_from_spec(const std::string& text, const Timing& defaults, std::uint64_t default_seed) {
  const Spec s = parse_spec(text);
  const Timing t = timing_of(s, defaults);
  const double a = s.required("amplitude");
  const std::string& type = s.type();
  auto seed = [&] {
    const double v = s.number("seed", double(default_seed));
    require(v >= 0 && v == std::floor(v) && v < 1.8e19, "excitation '" + type + "' key 'seed'", "must be a non-negative integer");
    return static_cast<std::uint64_t>(v);
  };
  if (type == "sweep") {
    const double f0 = s.number("f0", 1), f1 = s.number("f1", 100);
    return stepped_sweep({a, f0, f1, t, s.number("step", (f1 - f0) / 200)});
  }
  if (type == "chirp")
    return chirp({a, s.number("f0", 1), s.number("f1", 100), t,
                  s.word("law", "linear", {"linear", "log"}) == "log" ? ChirpLaw::Logarithmic : ChirpLaw::Linear});
  if (type == "multisine")
    return multisine({a, s.number("f0", 1), s.number("f1", 100), t, s.number("spacing", 0),
                      s.word("phases", "random", {"random", "schroeder"}) == "schroeder" ? MultisinePhases::Schroeder
                                                                                         : MultisinePhases::Random,
                      seed()});
  if (type == "rectangular" || type == "square_orbit")
    return rectangular({a, s.number("frequency", 10), t, type == "square_orbit"});
  if (type == "prbs")
    return prbs({a, s.integer("bits", 10), s.integer("samples_per_bit", 1), t, seed()});
  if (type == "white" || type == "pink")
    return band_limited_noise({a, s.number("f0", 0), s.number("f1", 0), t,
                               type == "pink" ? NoiseColour::Pink : NoiseColour::White, seed()});
  if (type == "spiral") return spiral({a, s.number("frequency", 5), t});
  return step({a, s.number("start", 0), t});
}

}  // namespace ambstudio::signals
