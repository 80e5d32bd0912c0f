#pragma once
// The continuous part of the AMB: four magnet coils on the reluctance network and a point mass.
// State (8): φ1…φ4 magnet flux per turn [Wb], x, y [m], vx, vy [m/s]; x, y in the sensors' frame (the
// retainer is centred there), the stator's magnetic centre may be offset (misalignment).
// Coil m:  v = R i + e,  e = N dφ/dt  (Faraday), and the network gives the magnetizing MMF F = P(x,y)⁻¹ φ.
// Eddy currents: one short-circuited secondary per magnet, modelled as a resistance R_e across the
// magnetizing branch (referred to the coil), so i = F/N + e/R_e — a voltage step makes the current jump
// (the sawtooth of figure 2.6). Mechanics: m a = F_magnetic − m g ŷ + f_external. With saturating iron the
// MMF for given fluxes is found by iterating the network's permeabilities at every evaluation.
// Hysteresis: each magnet's iron path adds a coercive MMF H_c·l·s, where s ∈ [−1, 1] is a play operator
// on the magnet's flux density (s moves by ΔB/width and saturates at ±1), so the MMF needed for a flux is
// larger while it rises than while it falls: a B–H loop of half-width H_c. s is a discrete memory state,
// updated by the simulator after every switching period.
// The plant's methods are const and pure in their arguments: what they remember between evaluations (the
// hysteresis memory and the network's expansion point) lives in a PlantContext that the caller owns, as
// Drake separates a System from its Context.
#include <Eigen/Dense>

#include "amb/reluctance_network.hpp"

namespace ambstudio::amb {

constexpr int kPlantStates = 8;
/// The plant state: φ1…φ4 magnet flux per turn [Wb], rotor position x, y [m], rotor velocity [m/s]. Use
/// fluxes(), position() and velocity() rather than raw indices.
using PlantState = Eigen::Matrix<double, kPlantStates, 1>;
template <class State>
auto fluxes(State&& s) { return s.template segment<kMagnets>(0); }
template <class State>
auto position(State&& s) { return s.template segment<2>(kMagnets); }
template <class State>
auto velocity(State&& s) { return s.template segment<2>(kMagnets + 2); }
/// |(x, y)|² of the rotor [m²].
inline double radial_squared(const PlantState& s) { return s(kMagnets) * s(kMagnets) + s(kMagnets + 1) * s(kMagnets + 1); }

/// Everything the plant computes at one instant (for the right-hand side and for recording).
struct PlantOutputs {
  Eigen::Vector4d current = Eigen::Vector4d::Zero();      ///< coil currents [A]
  Eigen::Vector4d magnetizing = Eigen::Vector4d::Zero();  ///< magnetizing currents F/N [A]
  Eigen::Vector4d emf = Eigen::Vector4d::Zero();      ///< N dφ/dt [V]
  MagneticState magnetic;                             ///< pole fluxes, flux densities, force
};

/// Options of the plant's evaluation.
struct PlantOptions {
  /// The network is solved exactly at an expansion point and used to first order around it: the linear
  /// map from magnet fluxes to magnet MMFs and pole fluxes, M(x, y) = [P⁻¹; Q P⁻¹] ≈ M0 + ∂M/∂x Δx +
  /// ∂M/∂y Δy; a new point is taken once the rotor has moved this far. The neglected second-order term
  /// is ≈ (Δ/g0)² ≈ 6·10⁻⁷ of the flux at the default 0.5 µm. 0 = solve the network exactly (with
  /// saturation: iterate it) at every evaluation.
  double network_refresh_distance = 0.5e-6;  ///< m
  /// Saturating iron: at an expansion point (x0, y0, φ0) the network is iterated, also at x0 ± h and
  /// y0 ± h; around it the MMFs and pole fluxes are S(x, y) + D(x, y)·(φ − φ0), with S the iterated
  /// solution at φ0 to first order in position and D the network linearized there (iron at its
  /// differential permeabilities), also to first order in position. A new point is taken once the rotor
  /// has moved farther than a position radius (at most network_refresh_distance) or the relative flux
  /// change max|φ − φ0|/max|φ0| exceeds a flux radius. Both radii are checked at every new point: the new
  /// expansion is compared with iterated solutions at the radius ahead, along the last change of the
  /// fluxes (position fixed) and of the position (fluxes fixed); each error is second order in its
  /// distance, so each radius is scaled until its error is within `saturation_tolerance` (relative).
  double saturation_tolerance = 1e-6;
  double max_flux_radius = 0.05;  ///< largest radius (relative flux change)
  /// An expansion point costs several iterated solutions; where the radii are so small that points serve
  /// fewer than this many evaluations each on average (a moving average over the last few points: deep
  /// saturation with large ripple, fast transients), the network is iterated directly for the next 64
  /// evaluations instead (doubling, up to 1024, while expanding keeps failing), then expansion is tried
  /// again. 0 = always expand.
  double min_evaluations_per_expansion = 3;
};

/// How the plant's network evaluations were obtained (for a run's summary).
struct NetworkStatistics {
  long expansions = 0;             ///< exact (iterated) network solutions taken as expansion points
  long iterated = 0;               ///< evaluations that iterated the saturated network directly (fall-back, or no expansion)
  double largest_error = 0;        ///< largest relative error of a saturated expansion at its checked radii
  double flux_radius = 0;          ///< the adapted flux radius at the end (saturation)
  double position_radius = 0;      ///< the adapted position radius at the end (saturation) [m]
};

/// [magnet MMFs; pole fluxes] of the network for given magnet fluxes.
using NetworkSolution = Eigen::Matrix<double, kMagnets + kPoles, 1>;

/// An expansion point of the network and what is kept around it: [S, S_x, S_y, D, D_x, D_y], the solution
/// at φ0 and its position derivatives, then the map of flux changes and its position derivatives (linear
/// iron: the network's flux map, with φ0 = 0 and S = 0; saturation: the network linearized at the point),
/// so that a prediction is one product with [1, Δx, Δy, Δφ, Δx·Δφ, Δy·Δφ].
struct NetworkExpansion {
  double x0 = 1e300, y0 = 1e300;  ///< m
  Eigen::Vector4d phi0 = Eigen::Vector4d::Zero();  ///< Wb per turn
  Eigen::Matrix<double, kMagnets + kPoles, 3 + 3 * kMagnets> terms;
};

/// What a plant's evaluations remember: the hysteresis memory (a discrete state) and the network cache
/// (the expansion point with its adaptive radii, see PlantOptions). MagneticPlant::make_context() gives
/// the initial one; each evaluator keeps its own (the simulator: one for the dynamics, one for the record,
/// so that what is recorded cannot change the dynamics).
struct PlantContext {
  Eigen::Vector4d hysteresis = Eigen::Vector4d::Zero();  ///< play-operator memory s ∈ [−1, 1] per magnet
  NetworkExpansion expansion;
  NetworkStatistics statistics;
  double flux_radius = 0;      ///< saturation: the adapted radius (relative flux change)
  double position_radius = 0;  ///< m, saturation: the adapted radius in position (≤ network_refresh_distance)
  long served = 0;             ///< saturation: evaluations served by the current expansion point
  double mean_served = 16;     ///< saturation: moving average of `served` over the last points
  double probed_level = 0;     ///< saturation: ReluctanceNetwork::saturation_level at the last radius check
  long probed_at = 0;          ///< saturation: expansion point of the last radius check
  long iterate_for = 0;        ///< saturation: evaluations still to iterate directly
  long iterate_next = 64;      ///< saturation: length of the next stretch of direct iteration
  IronPermeability saturated_permeability;  ///< warm start of the saturation iteration
};

class MagneticPlant {
 public:
  explicit MagneticPlant(const SystemParameters& p, const PlantOptions& options = {});

  /// The initial context: no hysteresis memory, no expansion point yet.
  PlantContext make_context() const;
  /// Outputs for state s and coil voltages v.
  PlantOutputs outputs(PlantContext& c, const PlantState& s, const Eigen::Vector4d& v) const;
  /// ds/dt for state s, coil voltages v and an external force on the rotor.
  PlantState derivative(PlantContext& c, const PlantState& s, const Eigen::Vector4d& v,
                        const Eigen::Vector2d& external_force) const;
  /// The magnetizing currents F/N of state s alone (what outputs() computes first; for the amplifiers'
  /// current samples and the DCM ripple, which need nothing else).
  Eigen::Vector4d magnetizing_current(PlantContext& c, const PlantState& s) const {
    return magnetizing_current_of(c, network_at(c, s));
  }
  /// Coil currents for given magnetizing currents and voltages (they differ by the eddy branch's e/R_e).
  Eigen::Vector4d coil_current(const Eigen::Vector4d& magnetizing, const Eigen::Vector4d& v) const;
  /// dφ/dt per volt of coil voltage at fixed magnetizing current: 1/N, or 1/(N(1 + R/R_e)) with eddy
  /// currents (e = (v − R i_mag)/(1 + R/R_e)). The flux is affine in the voltage with this slope.
  double flux_rate_per_volt() const { return flux_rate_per_volt_; }
  /// State with the rotor at (x, y), at rest, carrying the given coil currents (no eddy current).
  PlantState state_with_currents(double x, double y, const Eigen::Vector4d& currents) const;

  const ReluctanceNetwork& network() const { return network_; }
  /// The hysteresis memory `state` moved along a change of the magnet fluxes (per turn) from `before` to
  /// `after` (the play operator; unchanged without hysteresis).
  Eigen::Vector4d moved_hysteresis(const Eigen::Vector4d& state, const Eigen::Vector4d& flux_before,
                                   const Eigen::Vector4d& flux_after) const;
  /// ∂(dφ/dt)/∂s, per unit of hysteresis memory: the coercive MMF enters dφ/dt = a·v − b·(F + H_c·l·s)
  /// linearly, so the derivative is affine in the memory with this (negative) slope.
  double flux_rate_per_memory() const { return -flux_rate_per_mmf_ * coercive_mmf_; }

 private:
  using FluxMap = ReluctanceNetwork::FluxMap;
  /// A flux map to first order in position: m0 + Δx·mx + Δy·my.
  struct FirstOrderMap {
    FluxMap m0, mx, my;
  };
  static void set_expansion(NetworkExpansion& e, const NetworkSolution& s0, const NetworkSolution& sx,
                            const NetworkSolution& sy, const FirstOrderMap& d) {
    e.terms << s0, sx, sy, d.m0, d.mx, d.my;
  }
  FirstOrderMap expand_map(double x, double y, const IronPermeability& mu) const;
  NetworkSolution predict(const PlantContext& c, double x, double y, const Eigen::Vector4d& phi) const;
  /// [MMFs; pole fluxes] for magnet fluxes phi at (x, y).
  NetworkSolution network_solution(PlantContext& c, double x, double y, const Eigen::Vector4d& phi) const;
  NetworkSolution network_at(PlantContext& c, const PlantState& s) const;  ///< at the state's fluxes and position
  Eigen::Vector4d magnetizing_mmf(const PlantContext& c, const NetworkSolution& r) const;      ///< F, with the coercive MMF
  Eigen::Vector4d magnetizing_current_of(const PlantContext& c, const NetworkSolution& r) const;  ///< F/N
  /// The saturated network iterated (warm start: the context's last permeabilities).
  NetworkSolution iterated_solution(PlantContext& c, double x, double y, const Eigen::Vector4d& phi,
                                    ReluctanceNetwork::IronFluxDensity* iron = nullptr) const;
  void expand_saturated_at(PlantContext& c, double x, double y, const Eigen::Vector4d& phi) const;
  template <class ErrorAt>
  double probed_radius(PlantContext& c, double radius, double largest, ErrorAt error_at) const;

  ReluctanceNetwork network_;
  PlantOptions options_;
  double turns_, resistance_, eddy_resistance_, mass_, gravity_;
  double misalignment_x_, misalignment_y_;  ///< m, magnetic centre offset: the network sees x + mx, y + my
  bool eddy_;
  bool hysteresis_;
  double coercive_mmf_ = 0;   ///< H_c · (iron path length of a magnet)
  double flux_rate_per_volt_ = 0;  ///< 1/(N(1 + R/R_e)), see flux_rate_per_volt()
  double flux_rate_per_mmf_ = 0;   ///< R/(N²(1 + R/R_e)): dφ/dt per ampere-turn of magnetizing MMF
  double inverse_mass_ = 0;
  double width_flux_ = 0;     ///< hysteresis width in magnet flux (per turn)
  Eigen::Vector4d hysteresis_state_ = Eigen::Vector4d::Zero();
};

}  // namespace ambstudio::amb
