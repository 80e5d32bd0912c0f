#include "amb/magnetic_plant.hpp"

#include <algorithm>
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
      hysteresis_(p.hysteresis) {
  const auto& g = network_.geometry();
  coercive_mmf_ = p.coercive_field * (2 * g.pole_length + g.backiron_length + g.rotor_length);
  flux_rate_per_volt_ = 1.0 / (turns_ * (eddy_ ? 1.0 + resistance_ / eddy_resistance_ : 1.0));
  flux_rate_per_mmf_ = flux_rate_per_volt_ * resistance_ / turns_;
  inverse_mass_ = 1.0 / mass_;
  width_flux_ = p.hysteresis_width * g.pole_area;
}

PlantContext MagneticPlant::make_context() const {
  PlantContext c;
  c.flux_radius = 0.1 * options_.max_flux_radius;
  c.position_radius = options_.network_refresh_distance;
  c.saturated_permeability = network_.linear_permeability();
  return c;
}

Eigen::Vector4d MagneticPlant::moved_hysteresis(const Eigen::Vector4d& state, const Eigen::Vector4d& flux_before,
                                                const Eigen::Vector4d& flux_after) const {
  if (!hysteresis_) return state;
  const Eigen::Vector4d change = (flux_after - flux_before) / width_flux_;
  return (state + change).cwiseMax(-1.0).cwiseMin(1.0);
}

namespace {
// Central differences over ±h give the derivatives to O(h²); h is far below any geometric scale.
constexpr double kPositionStep = 1e-8;

// Relative error of b against the reference a, per block (MMFs, pole fluxes).
double relative_error(const Eigen::Matrix<double, kMagnets + kPoles, 1>& a,
                      const Eigen::Matrix<double, kMagnets + kPoles, 1>& b) {
  return std::max((a.head<kMagnets>() - b.head<kMagnets>()).cwiseAbs().maxCoeff() / a.head<kMagnets>().cwiseAbs().maxCoeff(),
                  (a.tail<kPoles>() - b.tail<kPoles>()).cwiseAbs().maxCoeff() / a.tail<kPoles>().cwiseAbs().maxCoeff());
}
}  // namespace

MagneticPlant::FirstOrderMap MagneticPlant::expand_map(double x, double y, const IronPermeability& mu) const {
  if (network_.has_linearization()) {
    const ReluctanceNetwork::Linearization l = network_.linearize(x, y, mu, PoleVector::Zero());
    return {l.m, l.mx, l.my};
  }
  const double h = kPositionStep;
  return {network_.flux_map(x, y, mu),
          (network_.flux_map(x + h, y, mu) - network_.flux_map(x - h, y, mu)) / (2 * h),
          (network_.flux_map(x, y + h, mu) - network_.flux_map(x, y - h, mu)) / (2 * h)};
}

NetworkSolution MagneticPlant::iterated_solution(PlantContext& c, double x, double y, const Eigen::Vector4d& phi,
                                                                ReluctanceNetwork::IronFluxDensity* iron) const {
  Eigen::Vector4d mmf;
  const MagneticState s = network_.solve_for_flux(x, y, phi, c.saturated_permeability, mmf, iron);
  NetworkSolution r;
  r << mmf, s.pole_flux;
  return r;
}

NetworkSolution MagneticPlant::predict(const PlantContext& c, double x, double y, const Eigen::Vector4d& phi) const {
  const NetworkExpansion& e = c.expansion;
  const double dx = x - e.x0, dy = y - e.y0;
  const Eigen::Vector4d dphi = phi - e.phi0;
  Eigen::Matrix<double, 3 + 3 * kMagnets, 1> w;
  w << 1, dx, dy, dphi, dx * dphi, dy * dphi;
  // (lazyProduct: Eigen's coefficient-based kernel, which for this fixed size beats the general one)
  if (!network_.saturates()) return e.terms.rightCols<3 * kMagnets>().lazyProduct(w.tail<3 * kMagnets>());
  return e.terms.lazyProduct(w);
}

// A radius checked at a probe: grown up to 2× (at most `largest`), then shrunk while the expansion's error
// there exceeds the tolerance; the error is second order in the distance, c·ρ², so ρ·√(tol/error) would
// just meet it (0.9 of it, at most 3 shrinks, at least 10⁻³·largest).
template <class ErrorAt>
double MagneticPlant::probed_radius(PlantContext& c, double radius, double largest, ErrorAt error_at) const {
  radius = std::min(2 * radius, largest);
  double error = error_at(radius);
  for (int k = 0; k < 3 && error > options_.saturation_tolerance && radius > 1e-3 * largest; ++k) {
    radius = std::max(1e-3 * largest, 0.9 * radius * std::sqrt(options_.saturation_tolerance / error));
    error = error_at(radius);
  }
  c.statistics.largest_error = std::max(c.statistics.largest_error, error);
  return radius;
}

void MagneticPlant::expand_saturated_at(PlantContext& c, double x, double y, const Eigen::Vector4d& phi) const {
  NetworkExpansion& e = c.expansion;
  // The probes look where the state is heading: along the last change of the fluxes and of the position
  // (the first point: all fluxes scaled, the rotor moving in y).
  const bool first = c.statistics.expansions == 0;
  Eigen::Vector4d flux_direction = first ? phi : Eigen::Vector4d(phi - e.phi0);
  if (!(flux_direction.cwiseAbs().maxCoeff() > 0)) flux_direction = phi;
  flux_direction /= flux_direction.cwiseAbs().maxCoeff();
  Eigen::Vector2d position_direction(x - e.x0, y - e.y0);
  if (first || !(position_direction.norm() > 0)) position_direction = Eigen::Vector2d(0, 1);
  position_direction.normalize();

  const double h = kPositionStep;
  e.x0 = x, e.y0 = y, e.phi0 = phi;  // (the rotor's own frame: x, y include the misalignment)
  ReluctanceNetwork::IronFluxDensity b;
  const NetworkSolution s0 = iterated_solution(c, x, y, phi, &b);
  const IronPermeability mu = c.saturated_permeability;  // the permeabilities of this solution
  const IronPermeability mu_d = network_.differential_permeability(b);
  if (network_.has_linearization()) {  // the linearized network and the tangent from one solve
    const ReluctanceNetwork::Linearization l = network_.linearize(x, y, mu_d, s0.tail<kPoles>());
    set_expansion(e, s0, l.tangent.col(0), l.tangent.col(1), {l.m, l.mx, l.my});
  } else {
    set_expansion(e, s0, (iterated_solution(c, x + h, y, phi) - iterated_solution(c, x - h, y, phi)) / (2 * h),
          (iterated_solution(c, x, y + h, phi) - iterated_solution(c, x, y - h, phi)) / (2 * h), expand_map(x, y, mu_d));
  }
  // The radii's errors depend on how deep the iron is in saturation: they are checked again once it is
  // 2 % deeper than at the last check, and at least every 64 points.
  const double level = network_.saturation_level(b);
  if (first || level > 1.02 * c.probed_level || c.statistics.expansions - c.probed_at >= 64) {
    const double scale = phi.cwiseAbs().maxCoeff();
    c.flux_radius = probed_radius(c, c.flux_radius, options_.max_flux_radius, [&](double r) {
      const Eigen::Vector4d probe = phi + r * scale * flux_direction;
      return relative_error(iterated_solution(c, x, y, probe), predict(c, x, y, probe));
    });
    c.position_radius = probed_radius(c, c.position_radius, options_.network_refresh_distance, [&](double r) {
      const Eigen::Vector2d probe = Eigen::Vector2d(x, y) + r * position_direction;
      return relative_error(iterated_solution(c, probe.x(), probe.y(), phi), predict(c, probe.x(), probe.y(), phi));
    });
    c.probed_level = level, c.probed_at = c.statistics.expansions;
  }
  c.saturated_permeability = mu;
  ++c.statistics.expansions;
  c.statistics.flux_radius = c.flux_radius;
  c.statistics.position_radius = c.position_radius;
}

NetworkSolution MagneticPlant::network_solution(PlantContext& c, double x, double y, const Eigen::Vector4d& phi) const {
  const bool saturates = network_.saturates();
  if (options_.network_refresh_distance <= 0) {
    if (!saturates) return network_.flux_map(x, y, network_.linear_permeability()) * phi;
    ++c.statistics.iterated;
    return iterated_solution(c, x, y, phi);
  }
  if (saturates && c.iterate_for > 0) {
    --c.iterate_for, ++c.statistics.iterated;
    return iterated_solution(c, x, y, phi);
  }
  const NetworkExpansion& e = c.expansion;
  const double radius = saturates ? c.position_radius : options_.network_refresh_distance;
  bool refresh = (x - e.x0) * (x - e.x0) + (y - e.y0) * (y - e.y0) > radius * radius;
  if (saturates && !refresh) refresh = (phi - e.phi0).cwiseAbs().maxCoeff() > c.flux_radius * e.phi0.cwiseAbs().maxCoeff();
  if (refresh) {
    if (saturates && c.statistics.expansions > 0) c.mean_served = 0.75 * c.mean_served + 0.25 * double(c.served);
    if (saturates && c.mean_served < options_.min_evaluations_per_expansion) {
      // Points too short-lived to pay for themselves (see PlantOptions): iterate for a while, twice as
      // long as last time if that was in vain too.
      c.mean_served = 16, c.iterate_for = c.iterate_next, c.iterate_next = std::min(2 * c.iterate_next, 1024L);
      return network_solution(c, x, y, phi);
    }
    if (saturates && c.mean_served > 2 * options_.min_evaluations_per_expansion) c.iterate_next = 64;
    c.served = 0;
    if (saturates) {
      expand_saturated_at(c, x, y, phi);
    } else {
      c.expansion.x0 = x, c.expansion.y0 = y;
      set_expansion(c.expansion, NetworkSolution::Zero(), NetworkSolution::Zero(), NetworkSolution::Zero(),
                     expand_map(x, y, network_.linear_permeability()));
      ++c.statistics.expansions;
    }
  }
  ++c.served;
  return predict(c, x, y, phi);
}

NetworkSolution MagneticPlant::network_at(PlantContext& c, const PlantState& s) const {
  const auto rotor = position(s);
  return network_solution(c, rotor.x() + misalignment_x_, rotor.y() + misalignment_y_, fluxes(s));
}

Eigen::Vector4d MagneticPlant::magnetizing_mmf(const PlantContext& c, const NetworkSolution& r) const {
  if (!hysteresis_) return r.head<kMagnets>();
  return r.head<kMagnets>() + coercive_mmf_ * c.hysteresis;  // the coil also supplies the coercive MMF
}

Eigen::Vector4d MagneticPlant::magnetizing_current_of(const PlantContext& c, const NetworkSolution& r) const {
  return magnetizing_mmf(c, r) / turns_;
}

PlantOutputs MagneticPlant::outputs(PlantContext& c, const PlantState& s, const Eigen::Vector4d& v) const {
  const NetworkSolution r = network_at(c, s);
  PlantOutputs o;
  o.magnetic = network_.state_from_pole_flux(r.tail<kPoles>());
  o.magnetizing = magnetizing_current_of(c, r);
  o.current = coil_current(o.magnetizing, v);
  o.emf = v - resistance_ * o.current;
  return o;
}

Eigen::Vector4d MagneticPlant::coil_current(const Eigen::Vector4d& magnetizing, const Eigen::Vector4d& v) const {
  if (!eddy_) return magnetizing;
  // i = i_mag + (v − R i)/R_e  ⇒  i = (i_mag + v/R_e)/(1 + R/R_e).
  return (magnetizing + v / eddy_resistance_) / (1.0 + resistance_ / eddy_resistance_);
}

// Only what the dynamics need (the same quantities as outputs()): with i_mag = F/N, dφ/dt = e/N =
// (v − R i_mag)/(N (1 + R/R_e)) (eddy branch; without it R/R_e = 0) = a·v − b·F, a = flux_rate_per_volt().
PlantState MagneticPlant::derivative(PlantContext& c, const PlantState& s, const Eigen::Vector4d& v,
                                     const Eigen::Vector2d& f_ext) const {
  const NetworkSolution r = network_at(c, s);
  const Eigen::Vector2d force = network_.force(r.tail<kPoles>());
  PlantState d;
  fluxes(d) = flux_rate_per_volt() * v - flux_rate_per_mmf_ * magnetizing_mmf(c, r);
  position(d) = velocity(s);
  velocity(d) = (force + f_ext) * inverse_mass_ - Eigen::Vector2d(0, gravity_);
  return d;
}

PlantState MagneticPlant::state_with_currents(double x, double y, const Eigen::Vector4d& currents) const {
  PlantState s = PlantState::Zero();
  fluxes(s) = network_.magnet_flux(network_.solve(x + misalignment_x_, y + misalignment_y_, turns_ * currents));
  position(s) = Eigen::Vector2d(x, y);
  return s;
}

}  // namespace ambstudio::amb
