#pragma once
// The continuous part of the AMB: four magnet coils on the reluctance network and a point mass.
// State (8): φ1…φ4 magnet flux per turn [Wb], x, y [m], vx, vy [m/s].
// Coil m:  v = R i + e,  e = N dφ/dt  (Faraday), and the network gives the magnetizing MMF F = P(x,y)⁻¹ φ.
// Eddy currents: one short-circuited secondary per magnet, modelled as a resistance R_e across the
// magnetizing branch (referred to the coil), so i = F/N + e/R_e — a voltage step makes the current jump
// (the sawtooth of figure 2.6). Mechanics: m a = F_magnetic − m g ŷ + f_external.
#include <Eigen/Dense>

#include "amb/reluctance_network.hpp"

namespace ambstudio::amb {

constexpr int kPlantStates = 8;
using PlantState = Eigen::Matrix<double, kPlantStates, 1>;

/// Everything the plant computes at one instant (for the right-hand side and for recording).
struct PlantOutputs {
  Eigen::Vector4d current = Eigen::Vector4d::Zero();  ///< coil currents [A]
  Eigen::Vector4d emf = Eigen::Vector4d::Zero();      ///< N dφ/dt [V]
  MagneticState magnetic;                             ///< pole fluxes, flux densities, force
};

class MagneticPlant {
 public:
  explicit MagneticPlant(const SystemParameters& p);

  /// Outputs for state s and coil voltages v.
  PlantOutputs outputs(const PlantState& s, const Eigen::Vector4d& v) const;
  /// ds/dt for state s, coil voltages v and an external force on the rotor.
  PlantState derivative(const PlantState& s, const Eigen::Vector4d& v, const Eigen::Vector2d& external_force) const;
  /// State with the rotor at (x, y), at rest, carrying the given coil currents (no eddy current).
  PlantState state_with_currents(double x, double y, const Eigen::Vector4d& currents) const;

  const ReluctanceNetwork& network() const { return network_; }

 private:
  ReluctanceNetwork network_;
  double turns_, resistance_, eddy_resistance_, mass_, gravity_;
  bool eddy_;
};

}  // namespace ambstudio::amb
