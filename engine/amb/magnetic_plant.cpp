#include "amb/magnetic_plant.hpp"

#include <cmath>

namespace ambstudio::amb {

MagneticPlant::MagneticPlant(const SystemParameters& p, const PlantOptions& options)
    : network_(p),
      options_(options),
      turns_(p.turns_per_magnet()),
      resistance_(p.coil_resistance),
      eddy_resistance_(p.eddy_resistance),
      mass_(p.mass),
      gravity_(p.gravity ? p.gravitational_acceleration : 0.0),
      misalignment_x_(p.misalignment_x),
      misalignment_y_(p.misalignment_y),
      eddy_(p.eddy_currents),
      saturated_permeability_(network_.linear_permeability()),
      hysteresis_(p.hysteresis) {
  const auto& g = network_.geometry();
  coercive_mmf_ = p.coercive_field * (2 * g.pole_length + g.backiron_length + g.rotor_length);
  width_flux_ = p.hysteresis_width * g.pole_area;
}

void MagneticPlant::update_hysteresis(const PlantState& before, const PlantState& after) {
  if (!hysteresis_) return;
  const Eigen::Vector4d change = (after.head<4>() - before.head<4>()) / width_flux_;
  hysteresis_state_ = (hysteresis_state_ + change).cwiseMax(-1.0).cwiseMin(1.0);
}

MagneticPlant::FluxMap MagneticPlant::exact_flux_map(double x, double y) const {
  const ReluctanceNetwork::PoleResponse q = network_.pole_response(x, y);
  const Eigen::Matrix4d pinv = (network_.linkage() * q).inverse();
  FluxMap m;
  m << pinv, q * pinv;
  return m;
}

// Central differences over ±h give the derivatives to O(h²); h is far below any geometric scale.
void MagneticPlant::expand_at(double x, double y) const {
  Expansion& e = expansion_;
  const double h = 1e-8;
  e.m0 = exact_flux_map(x, y);
  e.mx = (exact_flux_map(x + h, y) - exact_flux_map(x - h, y)) / (2 * h);
  e.my = (exact_flux_map(x, y + h) - exact_flux_map(x, y - h)) / (2 * h);
  e.x0 = x, e.y0 = y;
}

Eigen::Matrix<double, kMagnets + kPoles, 1> MagneticPlant::linear_network(double x, double y,
                                                                          const Eigen::Vector4d& phi) const {
  if (options_.network_refresh_distance <= 0) return exact_flux_map(x, y) * phi;
  const Expansion& e = expansion_;
  if ((x - e.x0) * (x - e.x0) + (y - e.y0) * (y - e.y0) >
      options_.network_refresh_distance * options_.network_refresh_distance) expand_at(x, y);
  return e.m0 * phi + (x - e.x0) * (e.mx * phi) + (y - e.y0) * (e.my * phi);
}

PlantOutputs MagneticPlant::outputs(const PlantState& s, const Eigen::Vector4d& v) const {
  const double x = s(4) + misalignment_x_, y = s(5) + misalignment_y_;
  const Eigen::Vector4d phi = s.head<4>();
  PlantOutputs o;
  Eigen::Vector4d mmf;
  if (network_.saturates()) {
    // Nonlinear iron: the MMF for these fluxes is iterated, warm-started from the last permeabilities.
    o.magnetic = network_.solve_for_flux(x, y, phi, saturated_permeability_, mmf);
  } else {
    const Eigen::Matrix<double, kMagnets + kPoles, 1> r = linear_network(x, y, phi);
    mmf = r.head<kMagnets>();
    o.magnetic = network_.state_from_pole_flux(r.tail<kPoles>());
  }
  if (hysteresis_) mmf += coercive_mmf_ * hysteresis_state_;  // the coil also supplies the coercive MMF
  o.magnetizing = mmf / turns_;
  o.current = coil_current(o.magnetizing, v);
  o.emf = v - resistance_ * o.current;
  return o;
}

Eigen::Vector4d MagneticPlant::coil_current(const Eigen::Vector4d& magnetizing, const Eigen::Vector4d& v) const {
  if (!eddy_) return magnetizing;
  // i = i_mag + (v − R i)/R_e  ⇒  i = (i_mag + v/R_e)/(1 + R/R_e).
  return (magnetizing + v / eddy_resistance_) / (1.0 + resistance_ / eddy_resistance_);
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
  s.head<4>() = network_.magnet_flux(network_.solve(x + misalignment_x_, y + misalignment_y_, turns_ * currents));
  s(4) = x, s(5) = y;
  return s;
}

}  // namespace ambstudio::amb
