#include "amb/force_surface.hpp"

#include <algorithm>
#include <cmath>

#include "amb/reluctance_network.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::amb {
namespace {

// Magnet MMFs of differential driving (power_amplifier.hpp, AmplifierBank): coil 1 (top) i0 + i_y, coil 3
// (bottom) i0 − i_y, coils 2 and 4 at i0; a coil's current cannot go below 0.
Eigen::Vector4d driving_mmf(const SystemParameters& p, double iy) {
  const double i0 = p.bias_current;
  return p.turns_per_magnet() * Eigen::Vector4d(i0 + iy, i0, i0 - iy, i0).cwiseMax(0.0);
}

Eigen::VectorXd grid(double range, int n) { return Eigen::VectorXd::LinSpaced(n, -range, range); }

}  // namespace

ForceSurface force_surface(const SystemParameters& system, const ForceSurfaceOptions& o) {
  const std::string where = "force surface";
  require(o.positions >= 2 && o.positions <= 1001, where + ": positions", "must lie in 2 … 1001, got " + std::to_string(o.positions));
  require(o.currents >= 2 && o.currents <= 1001, where + ": currents", "must lie in 2 … 1001, got " + std::to_string(o.currents));
  require(std::isfinite(o.position_range) && o.position_range >= 0, where + ": position range", "must be a finite number ≥ 0 m");
  require(std::isfinite(o.current_range) && o.current_range >= 0, where + ": current range", "must be a finite number ≥ 0 A");
  SystemParameters p = system;
  if (o.saturation) p.saturation = *o.saturation;
  validate(p, where + " of system '" + p.name + "'");
  const double g0 = p.nominal_air_gap();
  const double y_range = o.position_range > 0 ? o.position_range : p.retainer_clearance;
  const double i_range = o.current_range > 0 ? o.current_range : p.bias_current;
  require(y_range <= 0.9 * g0, where + ": position range",
          "must be at most 0.9 of the air gap, " + format_number(0.9 * g0) + " m, got " + format_number(y_range) + " m");
  require(i_range > 0, where + ": current range", "is 0: give one, the system has no bias current");

  const ReluctanceNetwork net(p);
  ForceSurface s;
  s.system = p.name;
  s.saturation = net.saturates();
  s.bias_current = p.bias_current;
  s.position = grid(y_range, o.positions);
  s.current = grid(i_range, o.currents);
  s.force.resize(o.positions, o.currents);
  for (int r = 0; r < o.positions; ++r)
    for (int c = 0; c < o.currents; ++c) s.force(r, c) = net.solve(0, s.position(r), driving_mmf(p, s.current(c))).force.y();

  // Central differences at the centre, steps far below the grid spacing but far above rounding (the force
  // is ≈ 10² N; the test checks them against the closed form to 1e-6).
  const double hi = 1e-4, hy = 1e-8;
  auto fy = [&](double y, double iy) { return net.solve(0, y, driving_mmf(p, iy)).force.y(); };
  s.current_stiffness = (fy(0, hi) - fy(0, -hi)) / (2 * hi);
  s.position_stiffness = (fy(hy, 0) - fy(-hy, 0)) / (2 * hy);

  // Least-squares plane through the grid, columns scaled to the ranges for conditioning.
  const Eigen::Index n = s.force.size();
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd f(n);
  for (int r = 0, k = 0; r < o.positions; ++r)
    for (int c = 0; c < o.currents; ++c, ++k) {
      a.row(k) << 1.0, s.current(c) / i_range, s.position(r) / y_range;
      f(k) = s.force(r, c);
    }
  const Eigen::Vector3d coef = a.colPivHouseholderQr().solve(f);
  s.plane_current_slope = coef(1) / i_range;
  s.plane_position_slope = coef(2) / y_range;
  const double total = (f.array() - f.mean()).square().sum();
  s.plane_r_squared = total > 0 ? 1.0 - (f - a * coef).squaredNorm() / total : 1.0;

  s.method = std::string(p.cross_coupling ? "full reluctance network" : "one series circuit per magnet") +
             (p.iron_reluctance ? (s.saturation ? ", saturating iron" : ", linear iron") : ", air gaps only") +
             "; differential driving: coil 1 i0 + i_y, coil 3 i0 - i_y (at least 0), coils 2 and 4 at i0; x = 0";
  return s;
}

}  // namespace ambstudio::amb
