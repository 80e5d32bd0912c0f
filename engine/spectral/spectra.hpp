#pragma once
// Nonparametric spectral estimates (Ljung, System Identification, ch. 6; MATLAB's pwelch, cpsd,
// tfestimate, etfe, spa): one-sided, in units²/Hz, frequencies in hertz.
#include <Eigen/Dense>
#include <complex>

#include "spectral/window.hpp"

namespace ambstudio::spectral {

struct Spectrum {
  Eigen::VectorXd frequencies_hz;
  Eigen::VectorXd values;  ///< one-sided power spectral density, units²/Hz (∫ values df = variance)
  int segments = 0;        ///< number of averaged segments (Welch) or lag-window length (Blackman–Tukey)
};

struct CrossSpectrum {
  Eigen::VectorXd frequencies_hz;
  Eigen::VectorXcd values;
  int segments = 0;
};

struct WelchOptions {
  Eigen::Index segment_length = 256;  ///< samples per segment (clipped to the record length)
  double overlap = 0.5;               ///< fraction of a segment shared with the next, in [0, 1)
  Window window = Window::Hann;
  bool detrend_mean = true;           ///< remove each segment's mean
};

/// Welch's averaged modified periodogram.
Spectrum welch_psd(const Eigen::VectorXd& x, double fs_hz, const WelchOptions& options = {});
/// Welch cross spectrum S_xy (conj(X)·Y convention, as MATLAB's cpsd(x, y)).
CrossSpectrum welch_cpsd(const Eigen::VectorXd& x, const Eigen::VectorXd& y, double fs_hz,
                         const WelchOptions& options = {});
/// H1 frequency-response estimate S_uy / S_uu (MATLAB's tfestimate).
CrossSpectrum transfer_estimate(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double fs_hz,
                                const WelchOptions& options = {});
/// Magnitude-squared coherence |S_uy|² / (S_uu S_yy).
Spectrum coherence(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double fs_hz, const WelchOptions& options = {});

/// Blackman–Tukey estimate: Fourier transform of the biased autocorrelation under a lag window of
/// `max_lag` lags (Hann by default). Spectrum::segments holds max_lag.
Spectrum blackman_tukey_psd(const Eigen::VectorXd& x, double fs_hz, Eigen::Index max_lag,
                            Window lag_window = Window::Hann);

struct EtfeOptions {
  /// Bins where |U| < min_input_fraction · max|U| are dropped (not excited).
  double min_input_fraction = 1e-3;
  /// Half-width in bins of a Hann frequency window applied to Y·conj(U) and |U|² (0 = raw ETFE).
  int smoothing_half_width = 0;
};

/// Empirical transfer-function estimate Y(f)/U(f) from one record (Ljung (6.24)); exact for a periodic
/// input whose record holds an integer number of periods.
CrossSpectrum etfe(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double fs_hz, const EtfeOptions& options = {});

}  // namespace ambstudio::spectral
