#include "spectral/spectra.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "spectral/fft.hpp"

namespace ambstudio::spectral {
namespace {

void check_signal(const Eigen::VectorXd& x, double fs, const char* where) {
  require(x.size() >= 2, where, "signal needs at least two samples");
  require(x.allFinite(), where, "signal contains NaN or Inf");
  require(std::isfinite(fs) && fs > 0, where, "sampling rate must be positive (Hz)");
}

Eigen::VectorXd bin_frequencies(Eigen::Index n, double fs) {
  Eigen::VectorXd f(n / 2 + 1);
  for (Eigen::Index k = 0; k < f.size(); ++k) f(k) = k * fs / double(n);
  return f;
}

// One-sided scale: interior bins carry the power of ±f.
double one_sided(Eigen::Index k, Eigen::Index n) { return (k == 0 || (n % 2 == 0 && k == n / 2)) ? 1.0 : 2.0; }

// Σ_segments conj(X)·Y with the Welch segmentation and window; returns the averaged one-sided density.
CrossSpectrum welch_core(const Eigen::VectorXd& x, const Eigen::VectorXd& y, double fs, const WelchOptions& o) {
  require(o.overlap >= 0 && o.overlap < 1, "Welch", "overlap must be in [0, 1)");
  require(o.segment_length >= 2, "Welch", "segment length must be at least 2");
  const Eigen::Index L = std::min<Eigen::Index>(o.segment_length, x.size());
  const Eigen::Index step = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::floor(L * (1.0 - o.overlap))));
  const Eigen::VectorXd w = make_periodic_window(o.window, L);
  const double norm = fs * w.squaredNorm();
  CrossSpectrum r;
  r.frequencies_hz = bin_frequencies(L, fs);
  r.values = Eigen::VectorXcd::Zero(L / 2 + 1);
  for (Eigen::Index start = 0; start + L <= x.size(); start += step) {
    Eigen::VectorXd xs = x.segment(start, L), ys = y.segment(start, L);
    if (o.detrend_mean) xs.array() -= xs.mean(), ys.array() -= ys.mean();
    const Eigen::VectorXcd X = fft_real(xs.cwiseProduct(w));
    const Eigen::VectorXcd Y = &x == &y ? X : fft_real(ys.cwiseProduct(w));
    r.values += X.conjugate().cwiseProduct(Y);
    ++r.segments;
  }
  for (Eigen::Index k = 0; k < r.values.size(); ++k) r.values(k) *= one_sided(k, L) / (norm * r.segments);
  return r;
}

}  // namespace

Spectrum welch_psd(const Eigen::VectorXd& x, double fs, const WelchOptions& o) {
  check_signal(x, fs, "welch_psd");
  const CrossSpectrum c = welch_core(x, x, fs, o);
  return {c.frequencies_hz, c.values.real(), c.segments};
}

CrossSpectrum welch_cpsd(const Eigen::VectorXd& x, const Eigen::VectorXd& y, double fs, const WelchOptions& o) {
  check_signal(x, fs, "welch_cpsd");
  check_signal(y, fs, "welch_cpsd");
  require(x.size() == y.size(), "welch_cpsd", "signals differ in length");
  return welch_core(x, y, fs, o);
}

CrossSpectrum transfer_estimate(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double fs, const WelchOptions& o) {
  CrossSpectrum s = welch_cpsd(u, y, fs, o);
  const Spectrum p = welch_psd(u, fs, o);
  for (Eigen::Index k = 0; k < s.values.size(); ++k) s.values(k) = p.values(k) > 0 ? s.values(k) / p.values(k) : 0.0;
  return s;
}

Spectrum coherence(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double fs, const WelchOptions& o) {
  const CrossSpectrum s = welch_cpsd(u, y, fs, o);
  const Spectrum pu = welch_psd(u, fs, o), py = welch_psd(y, fs, o);
  Spectrum c{s.frequencies_hz, Eigen::VectorXd::Zero(s.values.size()), s.segments};
  for (Eigen::Index k = 0; k < c.values.size(); ++k) {
    const double d = pu.values(k) * py.values(k);
    c.values(k) = d > 0 ? std::norm(s.values(k)) / d : 0.0;
  }
  return c;
}

Spectrum blackman_tukey_psd(const Eigen::VectorXd& x, double fs, Eigen::Index M, Window lag_window) {
  check_signal(x, fs, "blackman_tukey_psd");
  const Eigen::Index N = x.size();
  require(M >= 1 && M < N, "blackman_tukey_psd", "max_lag must be in [1, N)");
  const Eigen::VectorXd xc = x.array() - x.mean();
  // Biased autocorrelation via a zero-padded FFT (linear, not circular, correlation).
  Eigen::Index nfft = 1;
  while (nfft < 2 * N) nfft *= 2;
  Eigen::VectorXd padded = Eigen::VectorXd::Zero(nfft);
  padded.head(N) = xc;
  const Eigen::VectorXcd X = fft_real(padded);
  const Eigen::VectorXd r = inverse_fft_real(X.cwiseAbs2().cast<std::complex<double>>(), nfft) / double(N);
  // Lag window w(τ) for |τ| ≤ M: the right half of a symmetric window of length 2M + 1.
  const Eigen::VectorXd w = make_window(lag_window, 2 * M + 1).tail(M + 1);
  const Eigen::Index L = 2 * M + 2;  // circular grid holding lags −M … M without overlap
  Eigen::VectorXd c = Eigen::VectorXd::Zero(L);
  c(0) = r(0);
  for (Eigen::Index k = 1; k <= M; ++k) c(k) = c(L - k) = w(k) * r(k);
  const Eigen::VectorXcd S = fft_real(c);
  Spectrum s{bin_frequencies(L, fs), Eigen::VectorXd(S.size()), static_cast<int>(M)};
  for (Eigen::Index k = 0; k < S.size(); ++k) s.values(k) = one_sided(k, L) * std::max(0.0, S(k).real()) / fs;
  return s;
}

CrossSpectrum etfe(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double fs, const EtfeOptions& o) {
  check_signal(u, fs, "etfe");
  check_signal(y, fs, "etfe");
  require(u.size() == y.size(), "etfe", "input and output differ in length");
  require(o.min_input_fraction >= 0 && o.smoothing_half_width >= 0, "etfe", "options must be non-negative");
  const Eigen::VectorXcd U = fft_real(u), Y = fft_real(y);
  Eigen::VectorXcd num = Y.cwiseProduct(U.conjugate());
  Eigen::VectorXd den = U.cwiseAbs2();
  if (o.smoothing_half_width > 0) {
    const int h = o.smoothing_half_width;
    const Eigen::VectorXd w = make_window(Window::Hann, 2 * h + 3).segment(1, 2 * h + 1);
    Eigen::VectorXcd sn = Eigen::VectorXcd::Zero(num.size());
    Eigen::VectorXd sd = Eigen::VectorXd::Zero(den.size());
    for (Eigen::Index k = 0; k < num.size(); ++k)
      for (int j = -h; j <= h; ++j) {
        const Eigen::Index i = k + j;
        if (i < 0 || i >= num.size()) continue;
        sn(k) += w(j + h) * num(i);
        sd(k) += w(j + h) * den(i);
      }
    num = sn, den = sd;
  }
  const double umax = U.cwiseAbs().maxCoeff();
  const Eigen::VectorXd f = bin_frequencies(u.size(), fs);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < U.size(); ++k)
    if (std::abs(U(k)) >= o.min_input_fraction * umax && den(k) > 0) keep.push_back(k);
  require(!keep.empty(), "etfe", "the input has no energy at any frequency");
  CrossSpectrum r{Eigen::VectorXd(keep.size()), Eigen::VectorXcd(keep.size()), 1};
  for (size_t i = 0; i < keep.size(); ++i) {
    r.frequencies_hz(i) = f(keep[i]);
    r.values(i) = num(keep[i]) / den(keep[i]);
  }
  return r;
}

}  // namespace ambstudio::spectral
