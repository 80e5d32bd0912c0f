#pragma once
// Digital decoupled position controller, one per axis (reference section 2.1.2: PD for the sensed AMB,
// table 2.1; PID for the self-sensing AMB, table 2.2), sampled at control_frequency:
//   e[k] = r[k] − y[k],  u[k] = kp e[k] + ki T Σ e + kd (e[k] − e[k−1]) / T   (backward differences).
namespace ambstudio::amb {

class PositionController {
 public:
  PositionController(double kp, double ki, double kd, double sample_period)
      : kp_(kp), ki_(ki), kd_(kd), T_(sample_period) {}

  /// One sample: returns the current command (A) for reference r and measured position y (m).
  double update(double reference, double measured) {
    const double e = reference - measured;
    integral_ += e * T_;
    const double derivative = started_ ? (e - previous_) / T_ : 0.0;
    previous_ = e, started_ = true;
    return kp_ * e + ki_ * integral_ + kd_ * derivative;
  }

 private:
  double kp_, ki_, kd_, T_;
  double integral_ = 0, previous_ = 0;
  bool started_ = false;
};

}  // namespace ambstudio::amb
