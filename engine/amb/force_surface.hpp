#pragma once
// The bearing's static force surface (reference section 3.2.1, figure 3.3): the y force on the rotor over a
// grid of rotor position y and control current i_y, from the reluctance network (reluctance_network.hpp),
// in differential driving (figure 2.3: coil 1 (top) carries i0 + i_y, coil 3 (bottom) i0 − i_y, coils 2
// and 4 the bias i0, x = 0). Saturation can be switched on or off whatever the system file says, to show
// how far the iron bends the surface. Beside the grid: the linearisation at the centre, k_i and k_s of
// (2.3), and the least-squares plane through the grid with the share of the variability it explains (the
// reference fits one through figure 3.3 and finds 96.26 %).
#include <Eigen/Dense>
#include <optional>
#include <string>

#include "amb/system_parameters.hpp"

namespace ambstudio::amb {

struct ForceSurfaceOptions {
  /// Rotor position y from −position_range to +position_range [m]; 0: the system's retainer clearance
  /// (the rotor cannot go further). At most 0.9 of the nominal air gap.
  double position_range = 0;
  /// Control current i_y from −current_range to +current_range [A]; 0: the bias current (the full range of
  /// differential driving). Beyond the bias a coil's current stays at 0 (the amplifier cannot reverse it).
  double current_range = 0;
  int positions = 41;  ///< grid points along y, 2 … 1001
  int currents = 41;   ///< grid points along i_y, 2 … 1001
  /// Saturating iron on or off; unset: the system file's `saturation` key.
  std::optional<bool> saturation;
};

struct ForceSurface {
  std::string system;            ///< the system's name
  bool saturation = false;       ///< whether the iron saturated
  double bias_current = 0;       ///< A, i0
  Eigen::VectorXd position;      ///< m, rotor y (ascending; x = 0)
  Eigen::VectorXd current;       ///< A, control current i_y (ascending)
  /// N, the y force on the rotor: force(p, c) at position(p) and current(c); positive pulls upward.
  Eigen::MatrixXd force;
  /// The network linearised at the centre (y = 0, i_y = 0) by central differences: F ≈ k_i i_y + k_s y.
  double current_stiffness = 0;   ///< k_i [N/A]
  double position_stiffness = 0;  ///< k_s [N/m] (positive: the bearing is unstable without control)
  /// The least-squares plane F ≈ f0 + a·i_y + b·y through every grid point, and its R² (share of the force's
  /// variability about its mean that the plane explains, as (3.7)).
  double plane_current_slope = 0;   ///< a [N/A]
  double plane_position_slope = 0;  ///< b [N/m]
  double plane_r_squared = 0;
  /// How the numbers were obtained, in words (network variant, saturation, driving).
  std::string method;
};

/// Computes the surface for the system `p`. Throws InvalidInput for options out of range (naming the
/// option) and NumericalFailure if the saturated network does not converge at a grid point.
ForceSurface force_surface(const SystemParameters& p, const ForceSurfaceOptions& options = {});

}  // namespace ambstudio::amb
