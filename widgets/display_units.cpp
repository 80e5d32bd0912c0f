#include "widgets/display_units.hpp"

#include <map>

namespace ambstudio::widgets {

DisplayScale display_scale_of(const std::string& si_unit) {
  // Rotor excursions are tens of µm within a 250 µm clearance; velocities mm/s; the rest as SI.
  static const std::map<std::string, DisplayScale> table = {
      {"m", {"Position", QString::fromUtf8("\u00b5m"), 1e6}},
      {"m/s", {"Velocity", "mm/s", 1e3}},
      {"A", {"Current", "A", 1}},
      {"V", {"Voltage", "V", 1}},
      {"N", {"Force", "N", 1}},
      {"T", {"Flux density", "T", 1}},
      {"Wb", {"Flux", "Wb", 1}},
      {"s", {"Time", "s", 1}},
      {"Hz", {"Frequency", "Hz", 1}},
      {"1", {"Dimensionless", "1", 1}},
  };
  const auto it = table.find(si_unit);
  if (it != table.end()) return it->second;
  return {"Value", QString::fromStdString(si_unit), 1};
}

}  // namespace ambstudio::widgets
