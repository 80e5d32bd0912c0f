#include "amb/bearing_geometry.hpp"

#include <cmath>

namespace ambstudio::amb {

BearingGeometry make_geometry(const SystemParameters& p) {
  BearingGeometry g;
  // Poles 1, 2 around +y form coil 1 (top); 7, 0 around +x coil 2 (right); 5, 6 coil 3; 3, 4 coil 4.
  g.magnet_poles = {{{1, 2}, {7, 0}, {5, 6}, {3, 4}}};
  const std::array<double, kPoles> polarity = {+1, +1, -1, -1, +1, +1, -1, -1};  // N at 1, S 2, S 3, N 4, …
  for (int k = 0; k < kPoles; ++k) {
    g.pole_angle[k] = M_PI / 8 + k * M_PI / 4;
    g.pole_cos[k] = std::cos(g.pole_angle[k]);
    g.pole_sin[k] = std::sin(g.pole_angle[k]);
    g.pole_polarity[k] = polarity[k];
  }
  for (int m = 0; m < kMagnets; ++m)
    for (int k : g.magnet_poles[m]) g.pole_magnet[k] = m;
  g.pole_area = p.pole_width * p.axial_length;
  g.nominal_gap = p.nominal_air_gap();
  g.pole_length = p.stator_backiron_inner_radius - p.stator_pole_radius;
  g.backiron_length = 0.5 * (p.stator_backiron_inner_radius + p.stator_outer_radius) * M_PI / 4;
  g.backiron_area = (p.stator_outer_radius - p.stator_backiron_inner_radius) * p.axial_length;
  g.rotor_length = 0.5 * (p.journal_inner_radius + p.journal_outer_radius) * M_PI / 4;
  g.rotor_area = (p.journal_outer_radius - p.journal_inner_radius) * p.axial_length;
  return g;
}

double BearingGeometry::gap(int k, double x, double y) const {
  return nominal_gap - (x * pole_cos[k] + y * pole_sin[k]);
}

}  // namespace ambstudio::amb
