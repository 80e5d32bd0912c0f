#include "amb/magnetic_plant.hpp"

namespace ambstudio::amb {

MagneticPlant::MagneticPlant(const SystemParameters& p)
    : network_(p),
      turns_(p.turns_per_magnet()),
      resistance_(p.coil_resistance),
      eddy_resistance_(p.eddy_resistance),
      mass_(p.mass),
      gravity_(p.gravity ? p.gravitational_acceleration : 0.0),
      eddy_(p.eddy_currents) {}

PlantOutputs MagneticPlant::outputs(const PlantState& s, const Eigen::Vector4d& v) const {
  const auto Q = network_.pole_response(s(4), s(5));
  const Eigen::Matrix4d P = network_.linkage() * Q;
  const Eigen::Vector4d phi = s.head<4>();
  const Eigen::Vector4d mmf = P.partialPivLu().solve(phi);
  PlantOutputs o;
  const Eigen::Vector4d magnetizing = mmf / turns_;
  if (eddy_) {
    // i = i_mag + (v − R i)/R_e  ⇒  i = (i_mag + v/R_e)/(1 + R/R_e).
    o.current = (magnetizing + v / eddy_resistance_) / (1.0 + resistance_ / eddy_resistance_);
  } else {
    o.current = magnetizing;
  }
  o.emf = v - resistance_ * o.current;
  o.magnetic = network_.state_from_pole_flux(Q * mmf);
  return o;
}

PlantState MagneticPlant::derivative(const PlantState& s, const Eigen::Vector4d& v, const Eigen::Vector2d& f_ext) const {
  const PlantOutputs o = outputs(s, v);
  PlantState d;
  d.head<4>() = o.emf / turns_;
  d(4) = s(6);
  d(5) = s(7);
  d(6) = (o.magnetic.force.x() + f_ext.x()) / mass_;
  d(7) = (o.magnetic.force.y() + f_ext.y()) / mass_ - gravity_;
  return d;
}

PlantState MagneticPlant::state_with_currents(double x, double y, const Eigen::Vector4d& currents) const {
  PlantState s = PlantState::Zero();
  s.head<4>() = network_.permeance(x, y) * (turns_ * currents);
  s(4) = x, s(5) = y;
  return s;
}

}  // namespace ambstudio::amb
