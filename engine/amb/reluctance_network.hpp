#pragma once
// Lumped reluctance network of the bearing's magnetic circuit (reference section 2.1.2, [34]): per pole an
// MMF source (the pole's coil), the pole iron and the air gap (which depends on the rotor position);
// back-iron segments join neighbouring pole roots and rotor-iron segments join the points under them.
// Solving the network gives every pole flux, so electromagnetic cross-coupling between magnets appears by
// itself; with cross_coupling off each magnet is its own series circuit.
// Iron: linear (μr), or saturating, μr(B) = 1 + (μr − 1)/(1 + (|B|/B_sat)^n) per iron branch, solved by
// fixed-point iteration on the branch permeabilities.
// Force per pole from the air-gap flux density: f = B² A / (2 μ0), pulling the rotor toward the pole.
#include <Eigen/Dense>
#include <array>

#include "amb/bearing_geometry.hpp"

namespace ambstudio::amb {

constexpr double kMu0 = 4e-7 * M_PI;

using PoleVector = Eigen::Matrix<double, kPoles, 1>;

struct MagneticState {
  PoleVector pole_flux = PoleVector::Zero();     ///< Wb, positive from stator pole into the rotor
  PoleVector flux_density = PoleVector::Zero();  ///< T, pole_flux / pole area
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  ///< N on the rotor (x, y)
};

/// Relative permeability of every iron branch: 8 poles, 8 back-iron segments (pole k to k+1), 8 rotor
/// segments (under pole k to k+1).
constexpr int kIronBranches = 3 * kPoles;
using IronPermeability = Eigen::Matrix<double, kIronBranches, 1>;

class ReluctanceNetwork {
 public:
  explicit ReluctanceNetwork(const SystemParameters& p);

  /// The network is linear in the MMFs for given iron permeabilities: pole fluxes = Q · MMF (magnet MMFs,
  /// ampere-turns of each magnet's whole coil). One factorization gives all of Q.
  using PoleResponse = Eigen::Matrix<double, kPoles, kMagnets>;
  /// Q and the iron-branch fluxes per unit magnet MMF.
  struct Response {
    PoleResponse pole;
    Eigen::Matrix<double, kIronBranches, kMagnets> iron;
  };
  Response response(double x, double y, const IronPermeability& mu) const;
  /// Q with the iron at its unsaturated permeability.
  PoleResponse pole_response(double x, double y) const { return response(x, y, linear_permeability()).pole; }

  /// Pole fluxes, flux densities and force for rotor displacement (x, y) and magnet MMFs (saturation
  /// included when switched on). Throws NumericalFailure if a pole touches or saturation does not converge.
  MagneticState solve(double x, double y, const Eigen::Vector4d& magnet_mmf) const;

  /// Flux density of every iron branch [T].
  using IronFluxDensity = Eigen::Matrix<double, kIronBranches, 1>;

  /// The magnet MMFs that produce magnet fluxes φ (per turn), and the resulting magnetic state; with
  /// saturation this is the nonlinear inverse, iterated from `mu` (updated in place, a warm start).
  /// `iron_flux_density`, if given, receives the iron branches' flux densities of the solution.
  MagneticState solve_for_flux(double x, double y, const Eigen::Vector4d& magnet_flux, IronPermeability& mu,
                               Eigen::Vector4d& magnet_mmf, IronFluxDensity* iron_flux_density = nullptr) const;

  /// The network with the iron at permeabilities mu, as a linear map from magnet fluxes (per turn) to
  /// [magnet MMFs (rows 0–3); pole fluxes (rows 4–11)]: [P⁻¹; Q P⁻¹].
  using FluxMap = Eigen::Matrix<double, kMagnets + kPoles, kMagnets>;
  FluxMap flux_map(double x, double y, const IronPermeability& mu) const;

  /// Differential relative permeability of every iron branch, μ_d = (1/μ0)·dB/dH, at these flux
  /// densities: at the flux densities of a saturated solution (solve_for_flux), the network with μ_d is
  /// the saturated network linearized there. Equal to μr without saturation.
  IronPermeability differential_permeability(const IronFluxDensity& b) const;
  /// The network with permeabilities mu to first order in the rotor position, from one solve for unit
  /// pole sources: the flux map m with ∂m/∂x, ∂m/∂y at fixed permeabilities, and the tangent
  /// d[magnet MMFs; pole fluxes]/d(x, y) at fixed magnet fluxes of a solution with these pole fluxes
  /// (columns x, y). With mu the differential permeabilities of a saturated solution, the tangent is the
  /// saturated network's.
  struct Linearization {
    FluxMap m, mx, my;
    Eigen::Matrix<double, kMagnets + kPoles, 2> tangent;
  };
  /// Whether linearize() is available (the full network; otherwise use differences).
  bool has_linearization() const { return cross_coupling_ && iron_; }
  Linearization linearize(double x, double y, const IronPermeability& mu, const PoleVector& pole_flux) const;
  /// max |B|/B_sat over the iron branches (0 without saturation): how far into saturation the iron is.
  double saturation_level(const IronFluxDensity& b) const { return saturation_ ? b.cwiseAbs().maxCoeff() / b_sat_ : 0.0; }

  /// Permeance matrix P(x, y) of the unsaturated network: magnet fluxes φ = P · MMF, with φ_m the flux
  /// linked by magnet m's coil per turn (λ_m = N_magnet φ_m). The coil inductance matrix is N_magnet² · P.
  Eigen::Matrix4d permeance(double x, double y) const;

  /// Magnet fluxes φ (per turn) from the pole fluxes.
  Eigen::Vector4d magnet_flux(const MagneticState& s) const;
  /// Pole fluxes, flux densities and force for given pole fluxes.
  MagneticState state_from_pole_flux(const PoleVector& pole_flux) const;
  /// The force on the rotor (x, y) of these pole fluxes [N]: pole k pulls with B²A/(2μ0) = Φk²/(2μ0 A)
  /// along its axis.
  Eigen::Vector2d force(const PoleVector& pole_flux) const {
    const PoleVector square = pole_flux.cwiseAbs2();
    return {pull_x_.dot(square), pull_y_.dot(square)};
  }
  /// The 4×8 map from pole fluxes to magnet fluxes (½ · polarity on the magnet's two poles).
  const Eigen::Matrix<double, kMagnets, kPoles>& linkage() const { return linkage_; }

  const BearingGeometry& geometry() const { return geometry_; }
  bool saturates() const { return saturation_; }
  IronPermeability linear_permeability() const { return IronPermeability::Constant(mu_r_); }
  /// μr(B) of the saturation model (μr when saturation is off).
  double permeability_at(double flux_density) const;
  /// μ_d(B) = μ(B)² / (μ(B) − B μ'(B)) of the saturation model: B = μ0 μ(B) H ⇒ dB/dH = μ0 μ²/(μ − B μ').
  double differential_permeability_at(double flux_density) const;

 private:
  std::array<double, kPoles> pole_conductance(double x, double y, const IronPermeability& mu) const;
  std::array<double, kIronBranches> iron_areas() const;
  Response full_network(double x, double y, const IronPermeability& mu) const;
  template <int M>
  Eigen::Matrix<double, kIronBranches, M> full_network_fluxes(double x, double y, const IronPermeability& mu,
                                                              const Eigen::Matrix<double, kPoles, M>& sources) const;
  Response gaps_only(double x, double y) const;
  Response decoupled(double x, double y, const IronPermeability& mu) const;
  /// Step size control of the permeability fixed point.
  struct Relaxation {
    double weight = 1.0;
    IronPermeability last_update = IronPermeability::Zero();  ///< the previous unrelaxed step in log μ
  };
  /// Branch fluxes → branch flux densities.
  IronFluxDensity flux_density(const Eigen::Matrix<double, kIronBranches, 1>& branch_flux) const;
  /// New branch permeabilities from branch flux densities (relaxed for convergence).
  IronPermeability updated_permeability(const IronFluxDensity& flux_density, const IronPermeability& previous,
                                        Relaxation& relaxation) const;

  BearingGeometry geometry_;
  bool cross_coupling_, iron_, saturation_;
  double mu_r_, b_sat_, sharpness_;
  int integer_sharpness_;  ///< sharpness_ if it is a small integer, else 0
  double saturation_ratio_power(double flux_density) const;
  Eigen::Matrix<double, kMagnets, kPoles> linkage_ = Eigen::Matrix<double, kMagnets, kPoles>::Zero();
  Eigen::Matrix<double, kPoles, kMagnets> mmf_to_poles_ = Eigen::Matrix<double, kPoles, kMagnets>::Zero();
  PoleVector pull_x_, pull_y_;  ///< force per squared pole flux: cos, sin of the pole axis / (2 μ0 A)
};

}  // namespace ambstudio::amb
