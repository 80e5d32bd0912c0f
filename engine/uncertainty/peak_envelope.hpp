#pragma once
// The preprocessing of reference section 4.4.3: the noisy ETFE replaced by a piecewise-linear curve through a
// few of its peaks (figure 4.7), which the thesis fitter then follows and against which both fitters' over-bound
// is measured.
#include <Eigen/Dense>
#include <vector>

#include "uncertainty/magnitude_data.hpp"

namespace ambstudio::uncertainty {

struct PeakEnvelope {
  /// The samples the curve passes through, ascending: the first and last sample (step 3) and the highest sample
  /// of each non-empty interval (step 4), once each.
  std::vector<Eigen::Index> peaks;
  /// The curve at every sample [dB]: straight lines between adjacent peaks in dB over log frequency (step 5).
  Eigen::VectorXd db;
};

/// Steps 1–5 of section 4.4.3: the ETFE in dB (1); the frequency axis from the first to the last sample cut into
/// `intervals` intervals with logarithmically spaced boundaries (2; the reference's "number of peaks", twelve
/// there); the first and last samples as peaks (3); the highest sample of each interval (4); straight lines
/// between adjacent peaks (5). InvalidInput unless intervals ≥ 1 (the data are checked by the caller).
PeakEnvelope peak_envelope(const MagnitudeData& data, int intervals);

/// The reference both fitters' over-bound is measured against (weight_fit.hpp): the highest sample of each of
/// the `intervals` log-spaced intervals (steps 2 and 4), joined by straight lines in dB over log frequency,
/// constant from the first of them down to the first sample and from the last up to the last sample, and
/// raised to every sample above it [dB]. Unlike step 3's curve it is not pinned to the first and last samples,
/// which in a noisy ETFE may be dips that no weight can follow (the next sample can be several dB higher a
/// thousandth of a decade away). InvalidInput unless intervals ≥ 1.
Eigen::VectorXd upper_envelope(const MagnitudeData& data, int intervals);

/// The ETFE in dB, 20·log10|E|.
Eigen::VectorXd magnitude_db(const MagnitudeData& data);

}  // namespace ambstudio::uncertainty
