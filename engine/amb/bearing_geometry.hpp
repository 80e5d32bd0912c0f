#pragma once
// Geometry of the 8-pole heteropolar radial bearing (figure 2.1, table 2.1, figure 2.4): pole angles,
// the magnet each pole belongs to and its polarity, pole-face area, air gaps, iron path dimensions.
#include <array>

#include "amb/system_parameters.hpp"

namespace ambstudio::amb {

constexpr int kPoles = 8;
constexpr int kMagnets = 4;

struct BearingGeometry {
  /// Pole k sits at 22.5° + k·45° from the +x axis (k = 0 … 7).
  std::array<double, kPoles> pole_angle{};
  std::array<double, kPoles> pole_cos{}, pole_sin{};  ///< unit vector of each pole axis
  /// Magnet of each pole: 0 = coil 1 (top), 1 = coil 2 (right), 2 = coil 3 (bottom), 3 = coil 4 (left).
  std::array<int, kPoles> pole_magnet{};
  /// +1 where positive coil current drives flux from the stator pole into the rotor (N), −1 (S);
  /// around the stator N-S-S-N-N-S-S-N starting at the first pole of coil 1, so neighbouring poles of
  /// different magnets share a polarity (the reference's low cross-coupling winding scheme).
  std::array<double, kPoles> pole_polarity{};
  /// The two poles of each magnet.
  std::array<std::array<int, 2>, kMagnets> magnet_poles{};

  double pole_area = 0;        ///< pole width × axial length
  double nominal_gap = 0;      ///< r_p − r_j
  double pole_length = 0;      ///< iron path along a pole, r_c − r_p
  double backiron_length = 0;  ///< arc between neighbouring poles at the back-iron mean radius
  double backiron_area = 0;    ///< (r_s − r_c) × axial length
  double rotor_length = 0;     ///< arc between neighbouring poles at the journal mean radius
  double rotor_area = 0;       ///< (r_j − r_r) × axial length

  /// Air gap under pole k for rotor displacement (x, y): g0 − (x cos θk + y sin θk).
  double gap(int pole, double x, double y) const;
};

BearingGeometry make_geometry(const SystemParameters& p);

}  // namespace ambstudio::amb
