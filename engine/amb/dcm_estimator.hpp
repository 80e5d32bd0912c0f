#pragma once
// DCM self-sensing of the y axis (reference section 2.1.4): odd switching periods are measurement periods
// for coils 1 and 3 (fixed 50 % duty); over each, coil 1's current ripple gives i_max (2.8) and its mean
// the flux density estimate B̂, and (2.7) converts them into the position estimate ŷ. With dcm_bandwidth > 0,
// ŷ is low-passed (first order, exact for a held input: a = 1 − e^(−2π f_c Δt) per measurement Δt = 2/f_sw apart).
#include <optional>

#include "amb/dense_trajectory.hpp"
#include "amb/magnetic_plant.hpp"
#include "amb/pwm_period.hpp"
#include "amb/simulator.hpp"

namespace ambstudio::amb {

class DcmEstimator {
 public:
  /// `calibration` absent: i_max and B̂ are measured but ŷ stays 0 (what calibrate_dcm records).
  DcmEstimator(const SystemParameters& p, std::optional<DcmCalibration> calibration);

  /// At the start of switching period k: the last measurement is converted, and k is a measurement period
  /// if it is odd (and the system self-senses).
  void begin_period(long k);
  bool measuring() const { return measuring_; }
  /// Accumulates coil 1's current over the finished part [pwm.t0, t_reached] of a measurement period.
  void measure(const MagneticPlant& plant, PlantContext& context, DenseTrajectory& trajectory, const PwmPeriod& pwm,
               double t_reached);

  double position_estimate() const { return y_dcm_; }  ///< ŷ [m]
  const double* i_max() const { return &i_max_; }        ///< [A], held between measurements
  const double* b_hat() const { return &b_hat_; }        ///< [T]
  const double* y_dcm() const { return &y_dcm_; }        ///< [m]
  const std::optional<DcmCalibration>& calibration() const { return calibration_; }

 private:
  void finish_measurement();

  bool self_sensing_;
  double mu0_turns_, two_gap_m_;  ///< μ0 N and 2 g0 of B̂ = μ0 N ī / (2 g0)
  double smoothing_;              ///< a of ŷ ← ŷ + a (ŷ_raw − ŷ); 1 without a low-pass
  std::optional<DcmCalibration> calibration_;
  bool measuring_ = false;
  double ripple_integral_ = 0, ripple_duration_ = 0, ripple_max_ = -1e300;
  double i_max_ = 0, b_hat_ = 0, y_dcm_ = 0;
};

}  // namespace ambstudio::amb
