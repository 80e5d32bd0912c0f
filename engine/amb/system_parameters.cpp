#include "amb/system_parameters.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "amb/bundled_systems.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "io/atomic_file.hpp"
#include "io/json_text.hpp"

namespace ambstudio::amb {
namespace {

using nlohmann::json;
using P = SystemParameters;

// A number key with the range of values the model is meant for (about two decades around the reference's
// values, wider where a switch or effect starts at 0): outside it the simulation is physically meaningless
// or beyond what the integrator resolves (a resistance of 1e308 ohm, a 1e-300 m bearing), so it is refused
// before it runs.
struct NumberKey {
  const char* key;
  double P::*member;
  double min, max;
  const char* unit;
  const char* description;
};
struct SwitchKey {
  const char* key;
  bool P::*member;
  const char* description;
};

const std::vector<NumberKey>& number_keys() {
  static const std::vector<NumberKey> k = {
      {"kp", &P::kp, 0, 1e8, "A/m", "position controller proportional gain"},
      {"ki", &P::ki, 0, 1e11, "A/(m s)", "position controller integral gain (0 for PD)"},
      {"kd", &P::kd, 0, 1e5, "A s/m", "position controller derivative gain"},
      {"control_frequency", &P::control_frequency, 10, 1e6, "Hz", "digital position controller sample rate"},
      {"amplifier_kp", &P::amplifier_kp, 0, 1e3, "1/A", "amplifier PI current loop: duty per ampere of error"},
      {"amplifier_ki", &P::amplifier_ki, 0, 1e3, "1/A", "amplifier PI current loop: duty per ampere of error summed each switching period"},
      {"switching_frequency", &P::switching_frequency, 100, 1e6, "Hz", "PWM switching frequency"},
      {"duty_min", &P::duty_min, 0, 1, "1", "lower duty-cycle limit"},
      {"duty_max", &P::duty_max, 0, 1, "1", "upper duty-cycle limit"},
      {"supply_voltage", &P::supply_voltage, 0.1, 1e4, "V", "amplifier supply: the coil sees +V or -V"},
      {"bias_current", &P::bias_current, 1e-3, 1e3, "A", "bias current of differential driving"},
      {"coil_resistance", &P::coil_resistance, 0, 100, "ohm", "resistance of one magnet coil"},
      {"coil_turns", &P::coil_turns, 1, 1e4, "1", "turns per pole (two poles per magnet in series)"},
      {"relative_permeability", &P::relative_permeability, 1, 1e10, "1", "relative permeability of stator and rotor iron"},
      {"mass", &P::mass, 1e-3, 1e4, "kg", "mass of the point mass"},
      {"axial_length", &P::axial_length, 1e-3, 2, "m", "axial bearing length"},
      {"journal_inner_radius", &P::journal_inner_radius, 1e-3, 2, "m", "journal inner radius r_r"},
      {"journal_outer_radius", &P::journal_outer_radius, 1e-3, 2, "m", "journal outer radius r_j"},
      {"stator_pole_radius", &P::stator_pole_radius, 1e-3, 2, "m", "stator pole radius r_p"},
      {"stator_backiron_inner_radius", &P::stator_backiron_inner_radius, 1e-3, 2, "m", "stator back-iron inner radius r_c"},
      {"stator_outer_radius", &P::stator_outer_radius, 1e-3, 2, "m", "stator outer radius r_s"},
      {"pole_width", &P::pole_width, 1e-4, 1, "m", "pole width r_w"},
      {"retainer_clearance", &P::retainer_clearance, 1e-6, 1e-2, "m", "radial clearance of the retainer bearing"},
      {"gravitational_acceleration", &P::gravitational_acceleration, 0, 100, "m/s^2", "gravity, along -y"},
      {"eddy_resistance", &P::eddy_resistance, 0, 1e6, "ohm", "eddy-current resistance per magnet, referred to the coil"},
      {"saturation_flux_density", &P::saturation_flux_density, 0.01, 10, "T", "flux density at which the iron's permeability has halved"},
      {"saturation_sharpness", &P::saturation_sharpness, 0, 50, "1", "exponent n of the saturation curve mu_r(B) = 1 + (mu_r - 1)/(1 + (|B|/B_sat)^n)"},
      {"coercive_field", &P::coercive_field, 0, 1e6, "A/m", "hysteresis: coercive field of the iron"},
      {"hysteresis_width", &P::hysteresis_width, 0, 10, "T", "hysteresis: change of B over which the loop switches branch"},
      {"sensor_delay", &P::sensor_delay, 0, 0.1, "s", "delay of both position sensors (0 = none)"},
      {"dcm_bandwidth", &P::dcm_bandwidth, 0, 1e6, "Hz", "first-order low-pass of the DCM position estimate (0 = none)"},
      {"sensor_noise", &P::sensor_noise, 0, 1e-3, "m", "rms white noise per position-sensor sample (seeded)"},
      {"sensor_gain_error", &P::sensor_gain_error, -0.9, 10, "1", "relative gain error of the position sensors"},
      {"sensor_offset", &P::sensor_offset, -1e-3, 1e-3, "m", "offset of the position sensors"},
      {"imbalance_force", &P::imbalance_force, 0, 1e5, "N", "rotating imbalance force amplitude"},
      {"rotation_speed", &P::rotation_speed, 0, 1e5, "Hz", "rotor speed of the imbalance force"},
      {"amplifier_dead_time", &P::amplifier_dead_time, 0, 1e-3, "s", "bridge dead time (turn-on delay for positive current)"},
      {"amplifier_current_limit", &P::amplifier_current_limit, 0, 1e4, "A", "overcurrent comparator: a coil reaching it ends its +V pulse for the period (0 = none)"},
      {"misalignment_x", &P::misalignment_x, -1e-2, 1e-2, "m", "stator magnetic centre offset from the sensor origin, x"},
      {"misalignment_y", &P::misalignment_y, -1e-2, 1e-2, "m", "stator magnetic centre offset from the sensor origin, y"},
  };
  return k;
}

const std::vector<SwitchKey>& switch_keys() {
  static const std::vector<SwitchKey> k = {
      {"gravity", &P::gravity, "gravity acts on the rotor"},
      {"cross_coupling", &P::cross_coupling, "full reluctance network (else one isolated circuit per magnet)"},
      {"iron_reluctance", &P::iron_reluctance, "include stator and rotor iron reluctances"},
      {"eddy_currents", &P::eddy_currents, "one short-circuited secondary (a resistor) per magnet"},
      {"saturation", &P::saturation, "saturating iron (slower: the network is solved iteratively at every evaluation)"},
      {"hysteresis", &P::hysteresis, "magnetic hysteresis of each magnet's iron path (play-operator loop)"},
      {"dcm_self_sensing", &P::dcm_self_sensing, "estimate y from the coil-1 current ripple (DCM) instead of a sensor"},
  };
  return k;
}

const std::set<std::string> kHeaderKeys = {"format", "name", "description", "base", "controller"};

double parse_number(const std::string& text, const std::string& where) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  require(ec == std::errc() && ptr == text.data() + text.size() && std::isfinite(v), where,
          "'" + text + "' is not a finite number");
  return v;
}

bool parse_bool(const std::string& text, const std::string& where) {
  if (text == "true" || text == "on" || text == "1") return true;
  if (text == "false" || text == "off" || text == "0") return false;
  throw InvalidInput(where + ": '" + text + "' is not a switch value (true/false, on/off, 1/0)");
}

// Sets one key from text; returns false if the key is unknown.
bool assign(P& p, const std::string& key, const std::string& text, const std::string& where) {
  for (const auto& k : number_keys())
    if (key == k.key) return p.*k.member = parse_number(text, where), true;
  for (const auto& k : switch_keys())
    if (key == k.key) return p.*k.member = parse_bool(text, where), true;
  return false;
}

std::string unknown_key_message(const std::string& key) {
  std::string all = "controller";
  for (const auto& i : parameter_catalogue()) all += (all.empty() ? "" : ", ") + i.key;
  return "unknown key '" + key + "' (known keys: " + all + ")";
}

void apply_json(P& p, std::set<std::string>& seen, const json& j, const std::string& where) {
  for (const auto& [key, value] : j.items()) {
    if (kHeaderKeys.count(key)) continue;
    const std::string at = where + ": key '" + key + "'";
    std::string text;
    if (value.is_boolean())
      text = value.get<bool>() ? "true" : "false";
    else if (value.is_number())
      text = value.dump();
    else
      throw InvalidInput(at + ": expected a number or true/false");
    require(assign(p, key, text, at), where, unknown_key_message(key));
    seen.insert(key);
  }
}

SystemParameters load_recursive(const std::string& name_or_path, std::set<std::string>& seen, int depth) {
  require(depth < 8, name_or_path, "'base' chain is too deep (a cycle?)");
  const auto& bundled = bundled_system_files();
  const bool is_bundled = bundled.count(name_or_path) > 0;
  const std::string where = is_bundled ? "system '" + name_or_path + "'" : name_or_path;
  std::error_code error;
  if (!is_bundled)
    // The error_code form: a symlink loop or an unreadable directory is reported by read_text_file below.
    require(std::filesystem::exists(name_or_path, error) || error, name_or_path,
            "no such system file, and not a bundled system (bundled: sensed, self_sensing)");
  const std::string text = is_bundled ? bundled.at(name_or_path) : io::read_text_file(name_or_path);
  const json j = io::parse_json_text(text, where);
  require(j.is_object(), where, "expected a JSON object");
  // Compared as JSON, and the header strings checked: j.value() throws nlohmann's type_error on a wrong type.
  require(j.contains("format") && j["format"] == 1, where + ": key 'format'", "expected 1");
  const auto header_text = [&](const char* key, const std::string& fallback) {
    if (!j.contains(key)) return fallback;
    require(j[key].is_string(), where + ": key '" + key + "'", "expected a string");
    return j[key].get<std::string>();
  };
  SystemParameters p;
  if (j.contains("base")) {
    require(j["base"].is_string(), where + ": key 'base'", "expected the name or path of a system");
    p = load_recursive(j["base"].get<std::string>(), seen, depth + 1);
  }
  apply_json(p, seen, j, where);
  if (j.contains("controller")) {
    const std::string at = where + ": key 'controller'";
    require(j["controller"].is_string(), at, "expected \"pid\" or the path of a discrete state-space model file");
    p.controller = j["controller"].get<std::string>();
    require(p.controller == "pid" || !is_bundled, at, "a bundled system uses the PID");
    if (p.controller != "pid" && std::filesystem::path(p.controller).is_relative())
      p.controller = (std::filesystem::path(name_or_path).parent_path() / p.controller).string();
  }
  p.name = header_text("name", is_bundled ? name_or_path : std::filesystem::path(name_or_path).stem().string());
  p.description = header_text("description", "");
  return p;
}

}  // namespace

bool switch_value(const SystemParameters& p, const std::string& key) {
  for (const auto& k : switch_keys())
    if (key == k.key) return p.*k.member;
  throw InvalidInput("system: '" + key + "' is not a switch");
}

double number_value(const SystemParameters& p, const std::string& key) {
  for (const auto& k : number_keys())
    if (key == k.key) return p.*k.member;
  throw InvalidInput("system: '" + key + "' is not a number key");
}

void set_number_value(SystemParameters& p, const std::string& key, double value) {
  for (const auto& k : number_keys())
    if (key == k.key) return void(p.*k.member = value);
  throw InvalidInput("system: '" + key + "' is not a number key");
}

const std::vector<ParameterInfo>& parameter_catalogue() {
  static const std::vector<ParameterInfo> c = [] {
    std::vector<ParameterInfo> v;
    for (const auto& k : number_keys()) v.push_back({k.key, k.unit, k.description, false, k.min, k.max});
    for (const auto& k : switch_keys()) v.push_back({k.key, "", k.description, true, 0, 1});
    return v;
  }();
  return c;
}

std::vector<std::string> bundled_system_names() {
  std::vector<std::string> n;
  for (const auto& [name, _] : bundled_system_files()) n.push_back(name);
  return n;
}

std::pair<std::string, std::string> parse_override(const std::string& a) {
  const auto eq = a.find('=');
  require(eq != std::string::npos && eq > 0 && eq + 1 < a.size(), "--set '" + a + "'", "expected key=value");
  return {a.substr(0, eq), a.substr(eq + 1)};
}

SystemParameters load_system(const std::string& name_or_path, const std::map<std::string, std::string>& overrides) {
  std::set<std::string> seen;
  SystemParameters p = load_recursive(name_or_path, seen, 0);
  for (const auto& [key, value] : overrides) {
    if (key == "controller") {  // "pid" or a model file, relative to the working directory
      p.controller = value;
      continue;
    }
    require(assign(p, key, value, "override '" + key + "'"), "override", unknown_key_message(key));
    seen.insert(key);
  }
  const std::string where =
      bundled_system_files().count(name_or_path) ? "system '" + name_or_path + "'" : name_or_path;
  for (const auto& info : parameter_catalogue())
    require(seen.count(info.key), where, "key '" + info.key + "' is missing (" + info.description + ")");
  validate(p, where);
  return p;
}

void validate(const SystemParameters& p, const std::string& where) {
  for (const auto& k : number_keys()) {
    const double v = p.*k.member;
    require(v >= k.min && v <= k.max, where + ": key '" + k.key + "'",
            "must lie in " + format_number(k.min) + " … " + format_number(k.max) + " " + k.unit + ", got " +
                format_number(v));
  }
  auto positive = [&](double v, const char* key) {
    require(v > 0, where + ": key '" + key + "'", "must be positive, got " + format_number(v));
  };
  if (p.eddy_currents) positive(p.eddy_resistance, "eddy_resistance");
  if (p.hysteresis) {
    positive(p.coercive_field, "coercive_field");
    positive(p.hysteresis_width, "hysteresis_width");
    require(p.iron_reluctance, where + ": key 'hysteresis'", "needs iron_reluctance (hysteresis is a property of the iron)");
  }
  if (p.saturation) {
    require(p.saturation_sharpness >= 1, where + ": key 'saturation_sharpness'", "must be at least 1");
    require(p.iron_reluctance, where + ": key 'saturation'", "needs iron_reluctance (saturation is a property of the iron)");
  }
  require(p.amplifier_current_limit == 0 || p.amplifier_current_limit > p.bias_current,
          where + ": key 'amplifier_current_limit'", "must exceed bias_current (or be 0 = no limit)");
  require(p.amplifier_dead_time < 0.25 / std::max(p.switching_frequency, 1.0), where + ": key 'amplifier_dead_time'",
          "must be shorter than a quarter switching period");
  require(p.duty_min >= 0 && p.duty_max <= 1 && p.duty_min < p.duty_max, where + ": keys 'duty_min'/'duty_max'",
          "need 0 <= duty_min < duty_max <= 1, got " + format_number(p.duty_min) + " and " + format_number(p.duty_max));
  require(p.duty_min < 0.5 && p.duty_max > 0.5, where + ": keys 'duty_min'/'duty_max'",
          "the limits must include 50 % (zero mean coil voltage)");
  require(p.journal_inner_radius < p.journal_outer_radius && p.journal_outer_radius < p.stator_pole_radius &&
              p.stator_pole_radius < p.stator_backiron_inner_radius &&
              p.stator_backiron_inner_radius < p.stator_outer_radius,
          where + ": radii", "need journal_inner < journal_outer < stator_pole < stator_backiron_inner < stator_outer");
  require(p.retainer_clearance < p.nominal_air_gap(), where + ": key 'retainer_clearance'",
          "must be smaller than the air gap stator_pole_radius - journal_outer_radius (" +
              format_number(p.nominal_air_gap()) + " m)");
  require(p.pole_width < 2 * p.stator_pole_radius * std::sin(M_PI / 8), where + ": key 'pole_width'",
          "poles 45 degrees apart would overlap at this width");
  require(p.switching_frequency >= p.control_frequency, where + ": key 'control_frequency'",
          "must not exceed the switching frequency");
  require(std::hypot(p.misalignment_x, p.misalignment_y) + p.retainer_clearance < p.nominal_air_gap(),
          where + ": keys 'misalignment_x'/'misalignment_y'", "the rotor could touch a pole inside the retainer clearance");
}

}  // namespace ambstudio::amb
