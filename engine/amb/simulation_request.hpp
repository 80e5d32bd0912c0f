#pragma once
// SimulationRequest: one nonlinear simulation as a user asks for it — the `simulate` command and the GUI's
// simulation dialog fill the same type, so the same request gives the same record, bit for bit
// (DESIGN.md: engine requests are types of their own, shared by the CLI and the GUI). It is parsed from
// JSON or key=value pairs, says what is wrong before anything runs (as Ceres' Solver::Options::IsValid),
// and turns into the system and options of amb::simulate. summary_to_json is the one JSON form of a run's
// summary, for the CLI's --json and the GUI's result panel alike.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "amb/simulator.hpp"
#include "amb/system_parameters.hpp"

namespace ambstudio::amb {

struct SimulationRequest {
  std::string system = "sensed";                 ///< bundled system name or system file
  std::map<std::string, std::string> overrides;  ///< system keys to override: key → value text (--set)
  std::string controller;      ///< "" = the system's own; "pid", or a discrete state-space model file
  std::string excitation;      ///< DESIGN.md excitation spec or JSON file; "" = none
  std::uint64_t seed = 1;      ///< sensor noise and random excitations without a seed of their own
  int point = 1;               ///< injection point: 1 reference, 2 controller output, 3 output
  std::string axis = "y";      ///< injection axis: x, y or xy
  double duration_s = 0.1;     ///< simulated time
  double rate_hz = 10000;      ///< recorded rate: 1 MHz divided by an integer
  std::vector<std::string> signals;  ///< recorded signals in this order; empty = all
  bool clamp = false;          ///< go on along the retainer after contact (default: stop at delevitation)
  bool iterate_network = false;  ///< solve the reluctance network at every evaluation (PlantOptions)
  /// Where the record goes, for the memory estimate (not a JSON field): false when it is streamed to a
  /// file or not kept (the CLI), true when the whole record is held in memory (the GUI).
  bool record_in_memory = false;

  /// What would stop the run, each as "field: what is wrong (expected …)"; empty if it can run. Loads the
  /// system (with overrides and controller) and builds the excitation to check them.
  std::vector<std::string> problems() const;
  /// Ceres-style: true if valid; otherwise false and `error` (if given) holds the problems, one per line.
  bool is_valid(std::string* error = nullptr) const;
  /// Throws InvalidInput listing every problem.
  void validate() const;
};

/// The memory a run needs, estimated before it starts, and what it may use. Requests over the budget are a
/// problem of the request (SimulationRequest::problems), with the estimate in the message.
struct ResourceEstimate {
  double filter_bytes = 0;      ///< the streaming anti-alias filter's history: 16 B × taps × signals
  double excitation_bytes = 0;  ///< the excitation and its generation work: 24 B × samples × channels
  double record_bytes = 0;      ///< with record_in_memory: 8 B × samples × (signals + 1)
  double budget_bytes = 0;      ///< half the physical memory, or half the address-space limit (ulimit -v) if lower
  double total() const { return filter_bytes + excitation_bytes + record_bytes; }
};
/// Throws InvalidInput if the excitation spec cannot be read (problems() reports that separately).
ResourceEstimate estimate_resources(const SimulationRequest& request, const SystemParameters& system);
/// The numbers a run's record holds: samples × (recorded signals + the time), for memory and disk estimates.
double record_values(const SimulationRequest& request, const SystemParameters& system);

/// What amb::simulate needs for a request (the caller adds progress and cancellation to `options`).
struct PreparedSimulation {
  SystemParameters system;
  SimulationOptions options;
};
/// Validates the request and prepares it. Throws InvalidInput listing the problems.
PreparedSimulation prepare(const SimulationRequest& request);

/// Fields of the JSON form: system, set {key: value}, controller, excitation, seed, point, axis,
/// duration_s, rate_hz, signals [names], clamp, iterate_network; all optional (defaults as above).
/// Throws InvalidInput naming `where` and the field for unknown fields and wrong types.
SimulationRequest simulation_request_from_json(const nlohmann::json& j, const std::string& where);
nlohmann::json to_json(const SimulationRequest& request);
/// The key=value form of the same fields (set.KEY=value for an override, signals=a,b,c), e.g. from a
/// text box or a script. Throws InvalidInput for an item without '=' or an unknown key.
SimulationRequest simulation_request_from_key_values(const std::vector<std::string>& items, const std::string& where);

/// The summary of a run of `system` as JSON (DESIGN.md `simulate` summary: levitated, delevitation_time,
/// max_radial_m, realtime_factor, samples, and how it was obtained). Units are in the key names where
/// they are not SI base quantities of the key's meaning.
nlohmann::json summary_to_json(const SimulationSummary& summary, const SystemParameters& system);

}  // namespace ambstudio::amb
