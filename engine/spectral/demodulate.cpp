#include "spectral/demodulate.hpp"

#include <numbers>

#include "core/errors.hpp"
#include "spectral/fir_filter.hpp"

namespace ambstudio::spectral {

Eigen::VectorXd am_demodulate(const Eigen::VectorXd& x, double fs, const DemodulationOptions& o) {
  require(x.allFinite(), "am_demodulate", "signal contains NaN or Inf");
  require(o.envelope_cutoff_hz > 0 && o.envelope_cutoff_hz < o.band_low_hz, "am_demodulate",
          "envelope cutoff must be positive and below the band-pass");
  const FirFilter bp = design_bandpass(o.band_low_hz, o.band_high_hz, fs, o.filter_order);
  const FirFilter lp = design_lowpass(o.envelope_cutoff_hz, fs, o.filter_order);
  const Eigen::VectorXd rectified = apply_zero_phase(bp, x).cwiseAbs();
  return apply_zero_phase(lp, rectified) * (std::numbers::pi / 2.0);
}

}  // namespace ambstudio::spectral
