#include "amb/dcm_estimator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace ambstudio::amb {

DcmEstimator::DcmEstimator(const SystemParameters& p, std::optional<DcmCalibration> calibration)
    : self_sensing_(p.dcm_self_sensing), mu0_turns_(kMu0 * p.turns_per_magnet()), two_gap_m_(2 * p.nominal_air_gap()),
      smoothing_(p.dcm_bandwidth > 0 ? -std::expm1(-2 * std::numbers::pi * p.dcm_bandwidth * 2 / p.switching_frequency) : 1.0),
      calibration_(std::move(calibration)) {}

void DcmEstimator::begin_period(long k) {
  if (measuring_) finish_measurement();
  measuring_ = self_sensing_ && k % 2 == 1;
}

// (2.8): i_max = max over the period of (i − mean i) for coil 1, then (2.7).
void DcmEstimator::finish_measurement() {
  if (ripple_duration_ <= 0) return;
  const double mean = ripple_integral_ / ripple_duration_;
  i_max_ = ripple_max_ - mean;
  b_hat_ = mu0_turns_ * mean / two_gap_m_;
  if (calibration_) {
    const DcmCalibration& c = *calibration_;
    const double raw = (i_max_ - (c.k2 * b_hat_ * b_hat_ + c.k1 * b_hat_ + c.k0)) / c.k_dcm;
    y_dcm_ = smoothing_ == 1.0 ? raw : y_dcm_ + smoothing_ * (raw - y_dcm_);  // off: ŷ exactly as (2.7) gives it
  }
  ripple_integral_ = ripple_duration_ = 0, ripple_max_ = -1e300;
}

// Coil 1's current over a measurement period. Between its two edges (at T/4 and 3T/4, 50 % duty) the
// current is a straight line to within (T/τ)² ≈ 10⁻⁶ (τ = L/R), so its extremes are at the edges and at the
// period ends, and the trapezoids of the three pieces give the mean: both exact where a 1 MHz grid would
// miss the peak by up to 1 µs of slope (≈ 8 mA ≈ 90 µm of position). At an edge the current jumps by the
// eddy branch's share of the voltage step, so each piece takes its own voltage at its ends.
void DcmEstimator::measure(const MagneticPlant& plant, PlantContext& context, DenseTrajectory& trajectory,
                           const PwmPeriod& pwm, double t_reached) {
  std::array<double, 4> points = {pwm.t0, pwm.on(0), pwm.off(0), t_reached};
  for (int k = 1; k < 4; ++k) points[k] = std::clamp(points[k], pwm.t0, t_reached);
  std::array<Eigen::Vector4d, 4> magnetizing;
  for (int k = 0; k < 4; ++k) magnetizing[k] = plant.magnetizing_current(context, trajectory.at(points[k]));
  for (int k = 0; k < 3; ++k) {
    if (points[k + 1] <= points[k]) continue;
    const Eigen::Vector4d v = pwm.voltage(0.5 * (points[k] + points[k + 1]));
    const double a = plant.coil_current(magnetizing[k], v)(0), b = plant.coil_current(magnetizing[k + 1], v)(0);
    ripple_integral_ += 0.5 * (a + b) * (points[k + 1] - points[k]);
    ripple_duration_ += points[k + 1] - points[k];
    ripple_max_ = std::max({ripple_max_, a, b});
  }
}

}  // namespace ambstudio::amb
