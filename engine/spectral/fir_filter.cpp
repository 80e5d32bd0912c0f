#include "spectral/fir_filter.hpp"

#include <cmath>
#include <complex>
#include <numbers>

#include "core/errors.hpp"
#include "spectral/window.hpp"

namespace ambstudio::spectral {
namespace {

double sinc(double x) { return x == 0.0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x); }

// Ideal low-pass impulse response with normalized cutoff c = fc / (fs/2), centred on `mid`.
double ideal_lowpass(double c, double n, double mid) { return c * sinc(c * (n - mid)); }

void check_design(double fs, int order) {
  require(std::isfinite(fs) && fs > 0, "FIR design", "sampling rate must be positive");
  require(order >= 2 && order % 2 == 0, "FIR design", "order must be an even number >= 2 (linear phase, odd length)");
}

}  // namespace

FirFilter design_lowpass(double fc, double fs, int order) {
  check_design(fs, order);
  require(fc > 0 && fc < fs / 2, "FIR low-pass", "cutoff must lie between 0 and the Nyquist frequency");
  const Eigen::VectorXd w = make_window(Window::Hamming, order + 1);
  FirFilter f{Eigen::VectorXd(order + 1)};
  for (int n = 0; n <= order; ++n) f.taps(n) = w(n) * ideal_lowpass(2 * fc / fs, n, order / 2.0);
  f.taps /= f.taps.sum();  // unit DC gain
  return f;
}

FirFilter design_bandpass(double f1, double f2, double fs, int order) {
  check_design(fs, order);
  require(f1 > 0 && f2 > f1 && f2 < fs / 2, "FIR band-pass", "need 0 < f1 < f2 < Nyquist frequency");
  const Eigen::VectorXd w = make_window(Window::Hamming, order + 1);
  FirFilter f{Eigen::VectorXd(order + 1)};
  for (int n = 0; n <= order; ++n)
    f.taps(n) = w(n) * (ideal_lowpass(2 * f2 / fs, n, order / 2.0) - ideal_lowpass(2 * f1 / fs, n, order / 2.0));
  // Unit gain at the band centre.
  const double fc = 0.5 * (f1 + f2);
  std::complex<double> g = 0.0;
  for (int n = 0; n <= order; ++n) g += f.taps(n) * std::polar(1.0, -2 * std::numbers::pi * fc / fs * n);
  f.taps /= std::abs(g);
  return f;
}

Eigen::VectorXd apply_causal(const FirFilter& h, const Eigen::VectorXd& x) {
  const Eigen::Index N = x.size(), K = h.taps.size();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(N);
  for (Eigen::Index n = 0; n < N; ++n) {
    const Eigen::Index kmax = std::min(K - 1, n);
    double acc = 0.0;
    for (Eigen::Index k = 0; k <= kmax; ++k) acc += h.taps(k) * x(n - k);
    y(n) = acc;
  }
  return y;
}

Eigen::VectorXd apply_zero_phase(const FirFilter& h, const Eigen::VectorXd& x) {
  const Eigen::Index N = x.size(), K = h.taps.size(), d = h.delay();
  Eigen::VectorXd y(N);
  for (Eigen::Index n = 0; n < N; ++n) {
    double acc = 0.0;
    for (Eigen::Index k = 0; k < K; ++k) {
      const Eigen::Index i = n + d - k;
      if (i >= 0 && i < N) acc += h.taps(k) * x(i);
    }
    y(n) = acc;
  }
  return y;
}

}  // namespace ambstudio::spectral
