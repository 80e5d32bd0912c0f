#pragma once
// Two-state switching power amplifier with a PI current loop (reference section 2.1.2, tables 2.1/2.2).
// At the start of every switching period the coil current is sampled and the duty cycle set:
//   d = 0.5 + kp e + ki Σ e,  e = i_ref − i,  clamped to [duty_min, duty_max],
// (Σ over periods, not accumulated while the duty is clamped: anti-windup). The coil then sees +V for d·T
// and −V for the rest of the period, so d = 0.5 is zero mean voltage.
#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "amb/system_parameters.hpp"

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

/// The four amplifiers in differential driving mode (figure 2.3): the position controllers' current
/// commands become the coils' current references, which the amplifiers' PI loops follow.
class AmplifierBank {
 public:
  explicit AmplifierBank(const SystemParameters& p) : bias_current_(p.bias_current) {
    for (int m = 0; m < 4; ++m) amplifiers_.emplace_back(p.amplifier_kp, p.amplifier_ki, p.duty_min, p.duty_max);
    current_reference_.setConstant(p.bias_current);
  }
  /// Coil 1/3 (top/bottom) get i0 ± u_y, coil 2/4 (right/left) i0 ± u_x [A]; a reference cannot be negative.
  void command(const Eigen::Vector2d& u) {
    const double i0 = bias_current_;
    current_reference_ = Eigen::Vector4d(i0 + u.y(), i0 + u.x(), i0 - u.y(), i0 - u.x()).cwiseMax(0.0);
  }
  /// The duties of the coming period for the sampled coil currents [A]; while the DCM measures, coils 1
  /// and 3 run at the fixed measurement duty.
  const Eigen::Vector4d& update_duties(const Eigen::Vector4d& i, bool measuring) {
    for (int m = 0; m < 4; ++m) {
      const bool y_coil = m == 0 || m == 2;
      duty_(m) = measuring && y_coil ? PowerAmplifier::kMeasurementDuty : amplifiers_[m].duty(current_reference_(m), i(m));
    }
    return duty_;
  }
  const Eigen::Vector4d& current_reference() const { return current_reference_; }  ///< A
  const Eigen::Vector4d& duty() const { return duty_; }

 private:
  double bias_current_;
  std::vector<PowerAmplifier> amplifiers_;
  Eigen::Vector4d current_reference_, duty_ = Eigen::Vector4d::Constant(0.5);
};

}  // namespace ambstudio::amb
