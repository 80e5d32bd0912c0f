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
      flux_radius_(0.1 * options.max_flux_radius),
      position_radius_(options.network_refresh_distance),
      saturated_permeability_(network_.linear_permeability()),
      hysteresis_(p.hysteresis) {
  const auto& g = network_.geometry();
  coercive_mmf_ = p.coercive_field * (2 * g.pole_length + g.backiron_length + g.rotor_length);
  flux_rate_per_volt_ = 1.0 / (turns_ * (eddy_ ? 1.0 + resistance_ / eddy_resistance_ : 1.0));
  flux_rate_per_mmf_ = flux_rate_per_volt_ * resistance_ / turns_;
  inverse_mass_ = 1.0 / mass_;
  width_flux_ = p.hysteresis_width * g.pole_area;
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

MagneticPlant::NetworkSolution MagneticPlant::iterated_solution(double x, double y, const Eigen::Vector4d& phi,
                                                                ReluctanceNetwork::IronFluxDensity* iron) const {
  Eigen::Vector4d mmf;
  const MagneticState s = network_.solve_for_flux(x, y, phi, saturated_permeability_, mmf, iron);
  NetworkSolution r;
  r << mmf, s.pole_flux;
  return r;
}

MagneticPlant::NetworkSolution MagneticPlant::predict(double x, double y, const Eigen::Vector4d& phi) const {
  const Expansion& e = expansion_;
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
double MagneticPlant::probed_radius(double radius, double largest, ErrorAt error_at) const {
  radius = std::min(2 * radius, largest);
  double error = error_at(radius);
  for (int k = 0; k < 3 && error > options_.saturation_tolerance && radius > 1e-3 * largest; ++k) {
    radius = std::max(1e-3 * largest, 0.9 * radius * std::sqrt(options_.saturation_tolerance / error));
    error = error_at(radius);
  }
  statistics_.largest_error = std::max(statistics_.largest_error, error);
  return radius;
}

void MagneticPlant::expand_saturated_at(double x, double y, const Eigen::Vector4d& phi) const {
  Expansion& e = expansion_;
  // The probes look where the state is heading: along the last change of the fluxes and of the position
  // (the first point: all fluxes scaled, the rotor moving in y).
  const bool first = statistics_.expansions == 0;
  Eigen::Vector4d flux_direction = first ? phi : Eigen::Vector4d(phi - e.phi0);
  if (!(flux_direction.cwiseAbs().maxCoeff() > 0)) flux_direction = phi;
  flux_direction /= flux_direction.cwiseAbs().maxCoeff();
  Eigen::Vector2d position_direction(x - e.x0, y - e.y0);
  if (first || !(position_direction.norm() > 0)) position_direction = Eigen::Vector2d(0, 1);
  position_direction.normalize();

  const double h = kPositionStep;
  e.x0 = x, e.y0 = y, e.phi0 = phi;  // (the rotor's own frame: x, y include the misalignment)
  ReluctanceNetwork::IronFluxDensity b;
  const NetworkSolution s0 = iterated_solution(x, y, phi, &b);
  const IronPermeability mu = saturated_permeability_;  // the permeabilities of this solution
  const IronPermeability mu_d = network_.differential_permeability(b);
  if (network_.has_linearization()) {  // the linearized network and the tangent from one solve
    const ReluctanceNetwork::Linearization l = network_.linearize(x, y, mu_d, s0.tail<kPoles>());
    e.set(s0, l.tangent.col(0), l.tangent.col(1), {l.m, l.mx, l.my});
  } else {
    e.set(s0, (iterated_solution(x + h, y, phi) - iterated_solution(x - h, y, phi)) / (2 * h),
          (iterated_solution(x, y + h, phi) - iterated_solution(x, y - h, phi)) / (2 * h), expand_map(x, y, mu_d));
  }
  // The radii's errors depend on how deep the iron is in saturation: they are checked again once it is
  // 2 % deeper than at the last check, and at least every 64 points.
  const double level = network_.saturation_level(b);
  if (first || level > 1.02 * probed_level_ || statistics_.expansions - probed_at_ >= 64) {
    const double scale = phi.cwiseAbs().maxCoeff();
    flux_radius_ = probed_radius(flux_radius_, options_.max_flux_radius, [&](double r) {
      const Eigen::Vector4d probe = phi + r * scale * flux_direction;
      return relative_error(iterated_solution(x, y, probe), predict(x, y, probe));
    });
    position_radius_ = probed_radius(position_radius_, options_.network_refresh_distance, [&](double r) {
      const Eigen::Vector2d probe = Eigen::Vector2d(x, y) + r * position_direction;
      return relative_error(iterated_solution(probe.x(), probe.y(), phi), predict(probe.x(), probe.y(), phi));
    });
    probed_level_ = level, probed_at_ = statistics_.expansions;
  }
  saturated_permeability_ = mu;
  ++statistics_.expansions;
  statistics_.flux_radius = flux_radius_;
  statistics_.position_radius = position_radius_;
}

MagneticPlant::NetworkSolution MagneticPlant::network_solution(double x, double y, const Eigen::Vector4d& phi) const {
  const bool saturates = network_.saturates();
  if (options_.network_refresh_distance <= 0) {
    if (!saturates) return network_.flux_map(x, y, network_.linear_permeability()) * phi;
    ++statistics_.iterated;
    return iterated_solution(x, y, phi);
  }
  if (saturates && iterate_for_ > 0) {
    --iterate_for_, ++statistics_.iterated;
    return iterated_solution(x, y, phi);
  }
  const Expansion& e = expansion_;
  const double radius = saturates ? position_radius_ : options_.network_refresh_distance;
  bool refresh = (x - e.x0) * (x - e.x0) + (y - e.y0) * (y - e.y0) > radius * radius;
  if (saturates && !refresh) refresh = (phi - e.phi0).cwiseAbs().maxCoeff() > flux_radius_ * e.phi0.cwiseAbs().maxCoeff();
  if (refresh) {
    if (saturates && statistics_.expansions > 0) mean_served_ = 0.75 * mean_served_ + 0.25 * double(served_);
    if (saturates && mean_served_ < options_.min_evaluations_per_expansion) {
      // Points too short-lived to pay for themselves (see PlantOptions): iterate for a while, twice as
      // long as last time if that was in vain too.
      mean_served_ = 16, iterate_for_ = iterate_next_, iterate_next_ = std::min(2 * iterate_next_, 1024L);
      return network_solution(x, y, phi);
    }
    if (saturates && mean_served_ > 2 * options_.min_evaluations_per_expansion) iterate_next_ = 64;
    served_ = 0;
    if (saturates) {
      expand_saturated_at(x, y, phi);
    } else {
      expansion_.x0 = x, expansion_.y0 = y;
      expansion_.set(NetworkSolution::Zero(), NetworkSolution::Zero(), NetworkSolution::Zero(),
                     expand_map(x, y, network_.linear_permeability()));
      ++statistics_.expansions;
    }
  }
  ++served_;
  return predict(x, y, phi);
}

MagneticPlant::NetworkSolution MagneticPlant::network_at(const PlantState& s) const {
  return network_solution(s(4) + misalignment_x_, s(5) + misalignment_y_, s.head<4>());
}

Eigen::Vector4d MagneticPlant::magnetizing_mmf(const NetworkSolution& r) const {
  if (!hysteresis_) return r.head<kMagnets>();
  return r.head<kMagnets>() + coercive_mmf_ * hysteresis_state_;  // the coil also supplies the coercive MMF
}

Eigen::Vector4d MagneticPlant::magnetizing_current(const NetworkSolution& r) const { return magnetizing_mmf(r) / turns_; }

PlantOutputs MagneticPlant::outputs(const PlantState& s, const Eigen::Vector4d& v) const {
  const NetworkSolution r = network_at(s);
  PlantOutputs o;
  o.magnetic = network_.state_from_pole_flux(r.tail<kPoles>());
  o.magnetizing = magnetizing_current(r);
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
PlantState MagneticPlant::derivative(const PlantState& s, const Eigen::Vector4d& v, const Eigen::Vector2d& f_ext) const {
  const NetworkSolution r = network_at(s);
  const Eigen::Vector2d force = network_.force(r.tail<kPoles>());
  PlantState d;
  d.head<4>() = flux_rate_per_volt() * v - flux_rate_per_mmf_ * magnetizing_mmf(r);
  d(4) = s(6);
  d(5) = s(7);
  d.tail<2>() = (force + f_ext) * inverse_mass_ - Eigen::Vector2d(0, gravity_);
  return d;
}

PlantState MagneticPlant::state_with_currents(double x, double y, const Eigen::Vector4d& currents) const {
  PlantState s = PlantState::Zero();
  s.head<4>() = network_.magnet_flux(network_.solve(x + misalignment_x_, y + misalignment_y_, turns_ * currents));
  s(4) = x, s(5) = y;
  return s;
}

}  // namespace ambstudio::amb
