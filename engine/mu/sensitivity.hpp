#pragma once
// The AMB field's own robustness yardstick beside μ: the peak of the sensitivity function S = (I + L)⁻¹ of
// the loop L (controller × plant, broken at the plant input or output), per axis (each diagonal loop
// 1/(1 + L_ii), as an AMB engineer measures it) and for the MIMO loop (σ̄(S)), with the zone of ISO 14839-3
// it falls in. The reference's footnote 11 quotes the draft standard's zone limits 8, 12 and 14 dB (A/B, B/C,
// C/D); the published standard moved A/B to 9.5 dB — a setting, documented, not a constant.
#include <string>
#include <vector>

#include "lti/state_space.hpp"

namespace ambstudio::mu {

struct IsoZoneLimits {
  double ab_db = 8.0;   ///< below: zone A (newly commissioned machines)
  double bc_db = 12.0;  ///< below: zone B (unrestricted long-term operation)
  double cd_db = 14.0;  ///< below: zone C (limited operation); above: zone D (damage possible)
};

struct SensitivityPeak {
  double peak_db = 0;  ///< 20 log10 of the peak gain
  double frequency_hz = 0;
  char zone = 'A';
};

struct SensitivityReport {
  SensitivityPeak mimo;               ///< σ̄(S)
  std::vector<SensitivityPeak> axes;  ///< 1/(1 + L_ii) per diagonal loop
  IsoZoneLimits limits;
};

/// L square. Throws InvalidInput if it is not, and NumericalFailure if the closed loop (I + L)⁻¹ is unstable
/// (a sensitivity peak is a robustness measure of a stable loop only).
SensitivityReport sensitivity_report(const lti::StateSpace& L, const IsoZoneLimits& limits = {});

/// The zone of a peak in dB.
char iso_zone(double peak_db, const IsoZoneLimits& limits);

}  // namespace ambstudio::mu
