#pragma once
// Two-state switching power amplifier with a PI current loop (reference section 2.1.2, tables 2.1/2.2).
// At the start of every switching period the coil current is sampled and the duty cycle set:
//   d = 0.5 + kp e + ki Σ e,  e = i_ref − i,  clamped to [duty_min, duty_max],
// (Σ over periods, not accumulated while the duty is clamped: anti-windup). The coil then sees +V for d·T
// and −V for the rest of the period, so d = 0.5 is zero mean voltage.
#include <algorithm>

namespace ambstudio::amb {

class PowerAmplifier {
 public:
  PowerAmplifier(double kp, double ki, double duty_min, double duty_max)
      : kp_(kp), ki_(ki), dmin_(duty_min), dmax_(duty_max) {}

  /// Duty cycle for the coming period.
  double duty(double reference, double measured) {
    const double e = reference - measured;
    const double unclamped = 0.5 + kp_ * e + ki_ * (sum_ + e);
    const double d = std::clamp(unclamped, dmin_, dmax_);
    if (d == unclamped) sum_ += e;
    return d;
  }

  /// Forces the next periods' duty (DCM measurement periods run at a fixed 50 %).
  static constexpr double kMeasurementDuty = 0.5;

 private:
  double kp_, ki_, dmin_, dmax_;
  double sum_ = 0;
};

}  // namespace ambstudio::amb
