#pragma once
// One centre-aligned switching period of the four two-state amplifiers (section 2.1.2): coil m sees −V,
// +V on [on_m, off_m), then −V again. The simulator stops its integrator at each of the eight edges.
#include <Eigen/Dense>
#include <algorithm>
#include <array>

namespace ambstudio::amb {

struct PwmPeriod {
  double t0 = 0, period = 0, supply_voltage = 0;
  Eigen::Vector4d on = Eigen::Vector4d::Zero(), off = Eigen::Vector4d::Zero();  ///< +V on [on, off)

  /// Duty d centred on the period: on at t0 + (1 − d)T/2 + delay, off at t0 + (1 + d)T/2 (a turn-on delay
  /// longer than the pulse suppresses it).
  static PwmPeriod centre_aligned(double t0, double period, double supply_voltage, const Eigen::Vector4d& duty,
                                  const Eigen::Vector4d& turn_on_delay) {
    PwmPeriod p;
    p.t0 = t0, p.period = period, p.supply_voltage = supply_voltage;
    p.off = Eigen::Vector4d::Constant(t0) + 0.5 * period * (Eigen::Vector4d::Ones() + duty);
    p.on = (Eigen::Vector4d::Constant(t0) + 0.5 * period * (Eigen::Vector4d::Ones() - duty) + turn_on_delay)
               .cwiseMin(p.off);
    return p;
  }

  /// Coil voltages at t (an edge's new level from the edge on).
  Eigen::Vector4d voltage(double t) const {
    Eigen::Vector4d v;
    for (int m = 0; m < 4; ++m) v(m) = t >= on(m) && t < off(m) ? supply_voltage : -supply_voltage;
    return v;
  }
  /// The eight edges in time order.
  std::array<double, 8> sorted_edges() const {
    std::array<double, 8> e;
    for (int m = 0; m < 4; ++m) e[2 * m] = on(m), e[2 * m + 1] = off(m);
    std::sort(e.begin(), e.end());
    return e;
  }
};

}  // namespace ambstudio::amb
