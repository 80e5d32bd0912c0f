#pragma once
// The parameters and switches of a simulated AMB (reference tables 2.1 and 2.2), as read from a system
// file under resources/systems/ (flat snake_case keys in SI units) with `--set key=value` overrides.
#include <map>
#include <string>
#include <vector>

namespace ambstudio::amb {

struct SystemParameters {
  std::string name;
  std::string description;

  /// The position controller: "pid" (the decoupled PID below) or the path of a discrete state-space model
  /// file (key "controller" of the system file, relative to that file; see position_controller.hpp).
  std::string controller = "pid";
  // PID position controller (decoupled per axis): i_ref = kp e + ki ∫e + kd ė, e = reference − position.
  double kp = 0;                  ///< A/m
  double ki = 0;                  ///< A/(m s)
  double kd = 0;                  ///< A s/m
  double control_frequency = 0;  ///< Hz, digital controller sample rate
  // Two-state switching power amplifiers with a PI current loop, one per magnet.
  double amplifier_kp = 0;        ///< duty per ampere of current error
  double amplifier_ki = 0;        ///< duty per ampere of error accumulated once per switching period
  double switching_frequency = 0; ///< Hz
  double duty_min = 0, duty_max = 0;  ///< 1 (fractions of a switching period)
  double supply_voltage = 0;      ///< V: the coil sees +V or −V
  double bias_current = 0;        ///< A, differential driving mode (figure 2.3)
  double coil_resistance = 0;     ///< Ω per magnet coil
  double coil_turns = 0;          ///< turns per pole; a magnet (two poles in series) has 2·coil_turns
  double relative_permeability = 0;  ///< 1, of stator and rotor iron
  double mass = 0;                ///< kg, point mass
  // Geometry (table 2.1, figure 2.4), all in metres.
  double axial_length = 0;                ///< m
  double journal_inner_radius = 0;        ///< m, r_r
  double journal_outer_radius = 0;        ///< m, r_j
  double stator_pole_radius = 0;          ///< m, r_p (nominal air gap r_p − r_j)
  double stator_backiron_inner_radius = 0;///< m, r_c
  double stator_outer_radius = 0;         ///< m, r_s
  double pole_width = 0;                  ///< m, r_w
  double retainer_clearance = 0;          ///< m, radial excursion that counts as delevitation (section 2.1.1)
  double gravitational_acceleration = 0;  ///< m/s², acts along −y
  double eddy_resistance = 0;             ///< Ω, eddy-current loss resistance per magnet referred to the coil
  double saturation_flux_density = 0;     ///< T, where μr has fallen to half (saturation model)
  double saturation_sharpness = 0;        ///< exponent n of μr(B) = 1 + (μr − 1)/(1 + (|B|/B_sat)^n)
  double coercive_field = 0;              ///< A/m, half-width in H of the hysteresis loop
  double hysteresis_width = 0;            ///< T, change of B over which the loop switches branch

  // Effects the nominal parameter sets do not declare (0 = absent), for "measured" data with something in
  // it that a model lacks.
  double sensor_delay = 0;         ///< s, both position sensors
  /// Hz, first-order low-pass of the DCM position estimate, updated at each measurement (0 = none): the
  /// self-sensing module's bandwidth, an experiment switch for the late delevitation (issue 14)
  double dcm_bandwidth = 0;
  double sensor_noise = 0;         ///< m rms, white, per sensor sample (seeded by SimulationOptions::seed)
  double sensor_gain_error = 0;    ///< relative: reading = (1 + error)·position + offset
  double sensor_offset = 0;        ///< m
  double imbalance_force = 0;      ///< N, rotating force m_u·e·ω² at rotation_speed
  double rotation_speed = 0;       ///< Hz (rev/s)
  double amplifier_dead_time = 0;  ///< s, turn-on delay of the bridge for positive current
  double amplifier_current_limit = 0;  ///< A, cycle-by-cycle overcurrent comparator (0 = none)
  double misalignment_x = 0;       ///< m, offset of the stator's magnetic centre from the sensor origin
  double misalignment_y = 0;       ///< m

  // Switches.
  bool gravity = true;
  bool cross_coupling = true;   ///< full reluctance network; false: each magnet its own circuit
  bool iron_reluctance = true;  ///< include stator and rotor iron; false: air gaps only
  bool eddy_currents = false;
  bool saturation = false;      ///< saturating iron (needs iron_reluctance)
  bool hysteresis = false;      ///< magnetic hysteresis of each magnet's iron path
  /// DCM self-sensing of the y axis (section 2.1.4) replaces the y position sensor; x keeps its sensor.
  bool dcm_self_sensing = false;

  double nominal_air_gap() const { return stator_pole_radius - journal_outer_radius; }
  double turns_per_magnet() const { return 2.0 * coil_turns; }
};

/// One key of the system file: its name, unit and meaning (for --help, the GUI and error messages).
struct ParameterInfo {
  std::string key;
  std::string unit;
  std::string description;
  bool is_switch = false;
  double minimum = 0, maximum = 0;  ///< the values the model is meant for (validate refuses others)
};
const std::vector<ParameterInfo>& parameter_catalogue();
/// The value of switch `key` in p. Throws InvalidInput for a key that is not a switch.
bool switch_value(const SystemParameters& p, const std::string& key);
/// The value of number key `key` in p (SI units, as parameter_catalogue). Throws InvalidInput for a key
/// that is not a number key.
double number_value(const SystemParameters& p, const std::string& key);
/// Sets number key `key` of p to `value` (not validated: call validate). Throws InvalidInput for a key that
/// is not a number key.
void set_number_value(SystemParameters& p, const std::string& key, double value);

/// Names of the bundled systems ("sensed", "self_sensing").
std::vector<std::string> bundled_system_names();

/// Loads a bundled system by name or a system file by path, applies `overrides` (key → value text, as
/// from --set), and validates. A file may name a "base" system whose values it starts from. Throws
/// InvalidInput naming the file and key for unknown keys, malformed values, missing keys and physically
/// impossible values (non-positive mass or gap, inverted duty limits, radii out of order, …).
SystemParameters load_system(const std::string& name_or_path, const std::map<std::string, std::string>& overrides = {});

/// Parses "key=value" (one --set argument). Throws InvalidInput for a missing '='.
std::pair<std::string, std::string> parse_override(const std::string& assignment);

/// Checks every number against its range (parameter_catalogue) and the physical constraints between keys;
/// `where` prefixes messages.
void validate(const SystemParameters& p, const std::string& where);

}  // namespace ambstudio::amb
