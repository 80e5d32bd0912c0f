#include "fuzz_support.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

namespace ambstudio::fuzz {

void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::abort();
}

void check_message(const char* message) {
  const std::string m = message;
  if (m.empty()) finding("a documented error with an empty message");
  try {
    (void)nlohmann::json{{"message", m}}.dump();  // what app/cli/cli_app.cpp does with --json
  } catch (const nlohmann::json::type_error& e) {
    finding(std::string("error message is not valid UTF-8 (") + e.what() + "): " + m);
  }
}

void check_finite(double x, const std::string& what) {
  if (!std::isfinite(x)) finding(what + " is not finite");
}

void check_system(const amb::SystemParameters& p) {
  const double numbers[] = {p.kp,
                            p.ki,
                            p.kd,
                            p.control_frequency,
                            p.amplifier_kp,
                            p.amplifier_ki,
                            p.switching_frequency,
                            p.duty_min,
                            p.duty_max,
                            p.supply_voltage,
                            p.bias_current,
                            p.coil_resistance,
                            p.coil_turns,
                            p.relative_permeability,
                            p.mass,
                            p.axial_length,
                            p.journal_inner_radius,
                            p.journal_outer_radius,
                            p.stator_pole_radius,
                            p.stator_backiron_inner_radius,
                            p.stator_outer_radius,
                            p.pole_width,
                            p.retainer_clearance,
                            p.gravitational_acceleration,
                            p.eddy_resistance,
                            p.saturation_flux_density,
                            p.saturation_sharpness,
                            p.coercive_field,
                            p.hysteresis_width,
                            p.sensor_delay,
                            p.sensor_noise,
                            p.sensor_gain_error,
                            p.sensor_offset,
                            p.imbalance_force,
                            p.rotation_speed,
                            p.amplifier_dead_time,
                            p.amplifier_current_limit,
                            p.misalignment_x,
                            p.misalignment_y};
  for (double x : numbers) check_finite(x, "a number of the loaded system");
  check_finite(p.nominal_air_gap(), "the nominal air gap");
}

TempFile::TempFile(const std::uint8_t* data, std::size_t size, const std::string& suffix)
    : path_(std::filesystem::temp_directory_path() / ("ambstudio_fuzz_" + std::to_string(getpid()) + suffix)) {
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) finding("cannot write the temporary input file " + path_.string());
}

TempFile::~TempFile() {
  std::error_code ignored;
  std::filesystem::remove(path_, ignored);
}

}  // namespace ambstudio::fuzz
