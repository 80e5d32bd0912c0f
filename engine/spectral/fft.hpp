#pragma once
// Real-signal FFTs through FFTW3 (the de-facto standard FFT library).
#include <Eigen/Dense>
#include <complex>

namespace ambstudio::spectral {

/// One-sided DFT X[k] = Σ x[n] e^{−j2πkn/N}, k = 0 … N/2 (N/2 + 1 bins), unnormalized like MATLAB's fft.
Eigen::VectorXcd fft_real(const Eigen::VectorXd& x);
/// Inverse of fft_real for a length-n signal (normalized so that inverse_fft_real(fft_real(x), N) == x).
Eigen::VectorXd inverse_fft_real(const Eigen::VectorXcd& bins, Eigen::Index n);

}  // namespace ambstudio::spectral
