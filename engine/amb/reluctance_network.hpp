#pragma once
// Lumped reluctance network of the bearing's magnetic circuit (reference section 2.1.2, [34]): per pole an
// MMF source (the pole's coil), the pole iron and the air gap (which depends on the rotor position);
// back-iron segments join neighbouring pole roots and rotor-iron segments join the points under them.
// Solving the network gives every pole flux, so electromagnetic cross-coupling between magnets appears by
// itself; with cross_coupling off each magnet is its own series circuit. Iron is linear (μr).
// Force per pole from the air-gap flux density: f = B² A / (2 μ0), pulling the rotor toward the pole.
#include <Eigen/Dense>
#include <array>

#include "amb/bearing_geometry.hpp"

namespace ambstudio::amb {

constexpr double kMu0 = 4e-7 * M_PI;

struct MagneticState {
  std::array<double, kPoles> pole_flux{};     ///< Wb, positive from stator pole into the rotor
  std::array<double, kPoles> flux_density{};  ///< T, pole_flux / pole area
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  ///< N on the rotor (x, y)
};

class ReluctanceNetwork {
 public:
  explicit ReluctanceNetwork(const SystemParameters& p);

  /// Pole fluxes, flux densities and force for rotor displacement (x, y) and magnet MMFs
  /// (ampere-turns of each magnet's whole coil, N_magnet · i). Throws NumericalFailure if a pole touches.
  MagneticState solve(double x, double y, const Eigen::Vector4d& magnet_mmf) const;

  /// Permeance matrix P(x, y): magnet fluxes φ = P · MMF, with φ_m the flux linked by magnet m's coil per
  /// turn (λ_m = N_magnet φ_m). The coil inductance matrix is N_magnet² · P.
  Eigen::Matrix4d permeance(double x, double y) const;

  /// Magnet fluxes φ (per turn) from the pole fluxes.
  Eigen::Vector4d magnet_flux(const MagneticState& s) const;

  const BearingGeometry& geometry() const { return geometry_; }

 private:
  std::array<double, kPoles> pole_mmf(const Eigen::Vector4d& magnet_mmf) const;
  std::array<double, kPoles> pole_conductance(double x, double y) const;
  MagneticState full_network(double x, double y, const Eigen::Vector4d& magnet_mmf) const;
  MagneticState gaps_only(double x, double y, const Eigen::Vector4d& magnet_mmf) const;
  MagneticState decoupled(double x, double y, const Eigen::Vector4d& magnet_mmf) const;
  void add_forces(MagneticState& s) const;

  BearingGeometry geometry_;
  bool cross_coupling_, iron_;
  double pole_iron_reluctance_ = 0, backiron_reluctance_ = 0, rotor_reluctance_ = 0;
};

}  // namespace ambstudio::amb
