#pragma once
// Linear-phase FIR filters by the window method (Hamming), applied causally or with their group delay
// removed. Used for anti-alias filtering (decimation) and AM demodulation.
#include <Eigen/Dense>

namespace ambstudio::spectral {

struct FirFilter {
  Eigen::VectorXd taps;  ///< odd length, symmetric: group delay (taps.size() − 1)/2 samples
  Eigen::Index delay() const { return (taps.size() - 1) / 2; }
};

/// Low-pass with cutoff fc (Hz, −6 dB point) at sampling rate fs; `order` (even) + 1 taps.
FirFilter design_lowpass(double fc_hz, double fs_hz, int order);
/// Band-pass between f1 and f2 (Hz).
FirFilter design_bandpass(double f1_hz, double f2_hz, double fs_hz, int order);

/// Causal filtering y[n] = Σ h[k] x[n − k] with zero initial conditions (MATLAB's filter(h, 1, x)).
Eigen::VectorXd apply_causal(const FirFilter& h, const Eigen::VectorXd& x);
/// Filtering with the group delay compensated, same length as x: y[n] = Σ h[k] x[n + delay − k]
/// (zero-padded at both ends, so the first and last `delay` samples are transients).
Eigen::VectorXd apply_zero_phase(const FirFilter& h, const Eigen::VectorXd& x);

}  // namespace ambstudio::spectral
