#include "amb/simulation_request.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>

#include <sys/resource.h>
#include <unistd.h>

#include "amb/position_controller.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "spectral/streaming_decimator.hpp"
#include "signals/excitation_spec.hpp"

namespace ambstudio::amb {
namespace {

using nlohmann::json;

constexpr double kBaseRate = 1e6;  // the simulator's internal rate (simulator.cpp)
constexpr double kMaxDuration = 1e5;  // s: 2–3·10^9 periods of the bundled 20–30 kHz PWM, days of computing

std::map<std::string, std::string> overrides_with_controller(const SimulationRequest& r) {
  std::map<std::string, std::string> o = r.overrides;
  if (!r.controller.empty()) o["controller"] = r.controller;
  return o;
}

// The checks that need no system; each failure is one line.
void check_fields(const SimulationRequest& r, std::vector<std::string>& problems) {
  const auto need = [&](bool ok, const std::string& what) {
    if (!ok) problems.push_back(what);
  };
  need(r.point >= 1 && r.point <= 3, "point: " + std::to_string(r.point) + " is not an injection point (expected 1, 2 or 3)");
  need(r.axis == "x" || r.axis == "y" || r.axis == "xy", "axis: '" + r.axis + "' (expected x, y or xy)");
  need(std::isfinite(r.duration_s) && r.duration_s > 0 && r.duration_s <= kMaxDuration,
       "duration_s: must be a positive number of seconds, at most " + json(kMaxDuration).dump());
  const double factor = kBaseRate / r.rate_hz;
  need(std::isfinite(r.rate_hz) && r.rate_hz >= 1 && r.rate_hz <= kBaseRate &&
           std::abs(factor - std::round(factor)) < 1e-9 * factor,
       "rate_hz: " + json(r.rate_hz).dump() + " Hz (expected 1 MHz divided by an integer from 1 to 10^6, e.g. 10000)");
  for (auto it = r.signals.begin(); it != r.signals.end(); ++it)
    need(std::count(r.signals.begin(), it, *it) != 1, "signals: '" + *it + "' is listed twice");  // at its 2nd time
}

// Runs `f`; an InvalidInput becomes one problem line.
void collect(std::vector<std::string>& problems, const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    problems.push_back(e.what());
  }
}

signals::Excitation excitation_of(const SimulationRequest& r, const SystemParameters& p) {
  return signals::excitation_from_spec(r.excitation, {r.duration_s, p.control_frequency}, r.seed);
}

std::size_t recorded_signal_count(const SimulationRequest& r, const SystemParameters& p) {
  return r.signals.empty() ? recorded_signal_names(p).size() : r.signals.size();
}

// Half of what the machine (or ulimit -v) gives the process: the rest is for the program, its libraries and
// whatever else runs.
double memory_budget_bytes() {
  double bytes = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGESIZE));
  struct rlimit limit;
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) bytes = std::min(bytes, double(limit.rlim_cur));
  return 0.5 * bytes;
}

std::string gigabytes(double bytes) { return format_number(bytes / 1e9, 3) + " GB"; }

void check_resources(const SimulationRequest& r, const SystemParameters& p, std::vector<std::string>& problems) {
  const ResourceEstimate e = estimate_resources(r, p);
  if (e.total() <= e.budget_bytes) return;
  problems.push_back("resources: the run needs about " + gigabytes(e.total()) + " of memory (anti-alias filter " +
                     gigabytes(e.filter_bytes) + ", excitation " + gigabytes(e.excitation_bytes) + ", record " +
                     gigabytes(e.record_bytes) + "), more than the " + gigabytes(e.budget_bytes) + " available; " +
                     (e.filter_bytes >= std::max(e.excitation_bytes, e.record_bytes)
                          ? "record at a higher rate (a shorter filter) or fewer signals"
                      : e.excitation_bytes >= e.record_bytes ? "use a shorter excitation or a lower excitation rate"
                                                             : "record fewer signals, at a lower rate, or to a file"));
}

}  // namespace

double record_values(const SimulationRequest& r, const SystemParameters& p) {
  return std::ceil(r.duration_s * r.rate_hz) * double(recorded_signal_count(r, p) + 1);
}

ResourceEstimate estimate_resources(const SimulationRequest& r, const SystemParameters& p) {
  ResourceEstimate e;
  const double columns = double(recorded_signal_count(r, p));
  const int factor = int(std::lround(kBaseRate / r.rate_hz));
  if (factor > 1) e.filter_bytes = 16.0 * (spectral::automatic_filter_order(factor) + 1) * columns;
  if (!r.excitation.empty()) {
    const signals::ExcitationShape x = signals::excitation_shape(r.excitation, {r.duration_s, p.control_frequency});
    e.excitation_bytes = 24.0 * x.samples * x.channels;
  }
  if (r.record_in_memory) e.record_bytes = 8.0 * record_values(r, p);
  e.budget_bytes = memory_budget_bytes();
  return e;
}

std::vector<std::string> SimulationRequest::problems() const {
  std::vector<std::string> problems;
  check_fields(*this, problems);
  SystemParameters p;
  bool loaded = false;
  collect(problems, [&] { p = load_system(system, overrides_with_controller(*this)), loaded = true; });
  if (!loaded) return problems;
  collect(problems, [&] { make_position_controller(p, nullptr); });
  const std::vector<std::string> known = recorded_signal_names(p);
  for (const std::string& s : signals)
    if (std::find(known.begin(), known.end(), s) == known.end())
      problems.push_back("signals: system '" + p.name + "' records no signal named '" + s + "'");
  if (problems.empty()) collect(problems, [&] { check_resources(*this, p, problems); });
  if (!excitation.empty() && problems.empty())
    collect(problems, [&] {
      const signals::Excitation e = excitation_of(*this, p);
      require(axis != "xy" || e.values.cols() == 2, "excitation", "axis xy needs a two-channel excitation");
    });
  return problems;
}

bool SimulationRequest::is_valid(std::string* error) const {
  const std::vector<std::string> p = problems();
  if (error) {
    error->clear();
    for (const auto& line : p) *error += (error->empty() ? "" : "\n") + line;
  }
  return p.empty();
}

void SimulationRequest::validate() const {
  std::string error;
  if (!is_valid(&error)) throw InvalidInput("simulation request: " + error);
}

PreparedSimulation prepare(const SimulationRequest& r) {
  r.validate();
  PreparedSimulation s{load_system(r.system, overrides_with_controller(r)), {}};
  SimulationOptions& o = s.options;
  o.duration = r.duration_s;
  o.output_rate_hz = r.rate_hz;
  o.signals = r.signals;
  o.point = static_cast<InjectionPoint>(r.point);
  o.axis = r.axis == "x" ? InjectionAxis::X : r.axis == "y" ? InjectionAxis::Y : InjectionAxis::XY;
  o.on_contact = r.clamp ? ContactBehaviour::Clamp : ContactBehaviour::Stop;
  if (r.iterate_network) o.plant.network_refresh_distance = 0;
  o.seed = r.seed;
  if (!r.excitation.empty()) {
    const signals::Excitation e = excitation_of(r, s.system);
    o.injection = e.values;
    o.injection_rate_hz = e.sample_rate_hz;
  }
  return s;
}

SimulationRequest simulation_request_from_json(const json& j, const std::string& where) {
  require(j.is_object(), where, "a simulation request is a JSON object");
  SimulationRequest r;
  for (const auto& item : j.items()) {
    // Not a structured binding: the lambdas below use v, which clang before 16 cannot capture from one.
    const std::string& key = item.key();
    const json& v = item.value();
    const std::string at = where + ": field '" + key + "'";
    const auto text = [&] {
      require(v.is_string(), at, "expected a string");
      return v.get<std::string>();
    };
    const auto number = [&] {
      require(v.is_number(), at, "expected a number");
      return v.get<double>();
    };
    const auto whole = [&](int lo, int hi) {
      require(v.is_number_integer() && v.get<double>() >= lo && v.get<double>() <= hi, at,
              "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    };
    const auto flag = [&] {
      require(v.is_boolean(), at, "expected true or false");
      return v.get<bool>();
    };
    if (key == "system") r.system = text();
    else if (key == "controller") r.controller = text();
    else if (key == "excitation") r.excitation = text();
    else if (key == "axis") r.axis = text();
    else if (key == "seed") {
      require(v.is_number_unsigned(), at, "expected a whole number in [0, 2^64 - 1]");
      r.seed = v.get<std::uint64_t>();
    } else if (key == "point") whole(1, 3), r.point = v.get<int>();
    else if (key == "duration_s") r.duration_s = number();
    else if (key == "rate_hz") r.rate_hz = number();
    else if (key == "clamp") r.clamp = flag();
    else if (key == "iterate_network") r.iterate_network = flag();
    else if (key == "signals") {
      require(v.is_array(), at, "expected an array of signal names");
      for (const auto& s : v) {
        require(s.is_string(), at, "expected an array of signal names");
        r.signals.push_back(s.get<std::string>());
      }
    } else if (key == "set") {
      require(v.is_object(), at, "expected an object {key: value} of system keys");
      for (const auto& [k, value] : v.items())
        r.overrides[k] = value.is_string() ? value.get<std::string>() : value.dump();  // dump(): lossless
    } else {
      throw InvalidInput(at + ": unknown field (expected system, set, controller, excitation, seed, point, axis, "
                              "duration_s, rate_hz, signals, clamp, iterate_network)");
    }
  }
  return r;
}

json to_json(const SimulationRequest& r) {
  return {{"system", r.system},   {"set", r.overrides}, {"controller", r.controller},
          {"excitation", r.excitation}, {"seed", r.seed}, {"point", r.point},
          {"axis", r.axis},       {"duration_s", r.duration_s}, {"rate_hz", r.rate_hz},
          {"signals", r.signals}, {"clamp", r.clamp},   {"iterate_network", r.iterate_network}};
}

SimulationRequest simulation_request_from_key_values(const std::vector<std::string>& items, const std::string& where) {
  json j = json::object();
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    require(eq != std::string::npos && eq > 0, where + ": '" + item + "'", "expected key=value");
    // The items become JSON strings, and the request must serialise (to_json(r).dump()).
    require(is_valid_utf8(item), where + ": '" + item + "'", "is not valid UTF-8 text");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1), at = where + ": '" + key + "'";
    const auto number = [&] {
      double x = 0;
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), x);
      // Finite: JSON has no NaN or Inf, so to_json would write null, which from_json refuses.
      require(ec == std::errc() && end == value.data() + value.size() && std::isfinite(x), at,
              "'" + value + "' is not a number");
      return x;
    };
    if (key.rfind("set.", 0) == 0) {
      require(!j.contains("set") || j["set"].is_object(), at, "'set' was given a value; give system keys as set.KEY=value");
      j["set"][key.substr(4)] = value;
    } else if (key == "seed" || key == "point") {
      const double x = number();
      j[key] = x >= 0 && x == std::floor(x) && x < 1.8e19 ? json(static_cast<std::uint64_t>(x)) : json(x);
    } else if (key == "duration_s" || key == "rate_hz") j[key] = number();
    else if (key == "clamp" || key == "iterate_network") {
      require(value == "true" || value == "false", at, "expected true or false");
      j[key] = value == "true";
    } else if (key == "signals") {
      j[key] = json::array();
      for (std::size_t b = 0; b <= value.size();) {
        const std::size_t e = std::min(value.find(',', b), value.size());
        if (e > b) j[key].push_back(value.substr(b, e - b));
        b = e + 1;
      }
    } else j[key] = value;  // the string fields; unknown keys are refused by the JSON form
  }
  return simulation_request_from_json(j, where);
}

json summary_to_json(const SimulationSummary& s, const SystemParameters& p) {
  json dcm = nullptr;
  if (s.dcm)
    dcm = {{"k_dcm", s.dcm->k_dcm}, {"k0", s.dcm->k0}, {"k1", s.dcm->k1}, {"k2", s.dcm->k2},
           {"r_squared", s.dcm->r_squared}, {"method", s.dcm->method}};
  return {{"system", p.name},
          {"controller", s.controller},
          {"dcm_calibration", dcm},
          {"levitated", s.levitated},
          {"delevitation_time", s.levitated ? json(nullptr) : json(s.delevitation_time)},
          {"max_radial_m", s.max_radial_m},
          {"realtime_factor", s.realtime_factor},
          {"samples", s.samples},
          {"simulated_time", s.simulated_time},
          {"wall_time", s.wall_time},
          {"segments", s.segments},
          {"restarts", s.restarts},
          {"comparator_events", s.comparator_events},
          {"rhs_evaluations", s.rhs_evaluations},
          {"network", {{"expansions", s.network.expansions},
                       {"iterated", s.network.iterated},
                       {"largest_saturation_error", s.network.largest_error},
                       {"flux_radius", s.network.flux_radius},
                       {"position_radius_m", s.network.position_radius}}},
          {"method", s.method}};
}

}  // namespace ambstudio::amb
