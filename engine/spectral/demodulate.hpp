#pragma once
// AM demodulation of a coil current (figure 3.15 of the reference): band-pass around the carrier
// (the amplifier's switching frequency), full-wave rectification, low-pass to the envelope.
#include <Eigen/Dense>

namespace ambstudio::spectral {

struct DemodulationOptions {
  double band_low_hz = 0;        ///< band-pass lower edge (carrier − half bandwidth)
  double band_high_hz = 0;       ///< band-pass upper edge
  double envelope_cutoff_hz = 0; ///< low-pass cutoff of the envelope
  int filter_order = 128;        ///< order of both FIR filters (even)
};

/// Envelope of the carrier in x, scaled so that a pure sinusoid of amplitude a gives ≈ a
/// (the mean of |sin| is 2/π). Same length as x; the first and last filter_order samples are transients.
Eigen::VectorXd am_demodulate(const Eigen::VectorXd& x, double fs_hz, const DemodulationOptions& options);

}  // namespace ambstudio::spectral
