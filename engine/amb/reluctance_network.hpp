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

  /// The network is linear in the MMFs: pole fluxes = Q(x, y) · MMF. One factorization gives all of Q,
  /// which is what the simulator needs per right-hand-side evaluation.
  using PoleResponse = Eigen::Matrix<double, kPoles, kMagnets>;
  PoleResponse pole_response(double x, double y) const;
  /// Pole fluxes, flux densities and force for given pole fluxes.
  MagneticState state_from_pole_flux(const Eigen::Matrix<double, kPoles, 1>& pole_flux) const;
  /// The 4×8 map from pole fluxes to magnet fluxes (½ · polarity on the magnet's two poles).
  const Eigen::Matrix<double, kMagnets, kPoles>& linkage() const { return linkage_; }

  const BearingGeometry& geometry() const { return geometry_; }

 private:
  std::array<double, kPoles> pole_conductance(double x, double y) const;
  PoleResponse full_network(double x, double y) const;
  PoleResponse gaps_only(double x, double y) const;
  PoleResponse decoupled(double x, double y) const;

  Eigen::Matrix<double, kMagnets, kPoles> linkage_ = Eigen::Matrix<double, kMagnets, kPoles>::Zero();
  Eigen::Matrix<double, kPoles, kMagnets> mmf_to_poles_ = Eigen::Matrix<double, kPoles, kMagnets>::Zero();

  BearingGeometry geometry_;
  bool cross_coupling_, iron_;
  double pole_iron_reluctance_ = 0, backiron_reluctance_ = 0, rotor_reluctance_ = 0;
};

}  // namespace ambstudio::amb
