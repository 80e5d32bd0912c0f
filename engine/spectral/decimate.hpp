#pragma once
// Decimation of a simulated or measured record to a model's sampling rate (reference section 3.5):
// anti-alias low-pass, keep every n-th sample, discard the filter's transients, and optionally rescale
// the result to the original spread ((3.20) with α from (3.21) range or (3.22) IQR).
#include <Eigen/Dense>
#include <string>

namespace ambstudio::spectral {

enum class Rescaling {
  None,
  Range,               ///< α = (max x − min x)/(max y − min y), (3.21): sensitive to outliers
  InterquartileRange,  ///< α = IQR(x)/IQR(y), (3.22): the reference's robust choice
};

struct DecimationOptions {
  /// Anti-alias FIR order (even); the cutoff is 0.8 of the new Nyquist frequency. 0 = automatic:
  /// 8 × factor, at least 60 (see automatic_filter_order in streaming_decimator.hpp).
  int filter_order = 0;
  /// Drop the output samples whose filter window reached past either end of the record.
  bool discard_transients = true;
  Rescaling rescaling = Rescaling::None;
};

struct DecimationResult {
  Eigen::MatrixXd values;         ///< decimated samples × signals
  double sample_rate_hz = 0;      ///< fs / factor
  Eigen::Index first_sample = 0;  ///< index in the original record of the first output sample
  Eigen::VectorXd alpha;          ///< rescaling factor per signal (1 when not rescaled)
};

/// Decimates every column of x (samples × signals) by the integer `factor`.
DecimationResult decimate(const Eigen::MatrixXd& x, double fs_hz, int factor, const DecimationOptions& options = {});

/// (3.20): y ← (y − ȳ)·α + x̄, with α from (3.21) or (3.22). Returns α.
double rescale_to(const Eigen::VectorXd& original, Eigen::VectorXd& decimated, Rescaling how);

}  // namespace ambstudio::spectral
