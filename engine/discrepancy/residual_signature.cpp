#include "discrepancy/residual_signature.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

#include "core/errors.hpp"
#include "lti/simulate.hpp"
#include "spectral/spectra.hpp"
#include "stats/moments.hpp"

namespace ambstudio::discrepancy {
namespace {

Eigen::VectorXd centred(const Eigen::VectorXd& x) { return x.array() - x.mean(); }

/// ρ(τ), τ = 0 … M, of a centred series (biased estimator, ρ(0) = 1; 0 for a constant series).
Eigen::VectorXd autocorrelation(const Eigen::VectorXd& x, int M) {
  const Eigen::Index N = x.size();
  Eigen::VectorXd r = Eigen::VectorXd::Zero(M + 1);
  const double r0 = x.squaredNorm();
  if (r0 == 0) return r;
  for (int t = 0; t <= M && t < N; ++t) r[t] = x.head(N - t).dot(x.tail(N - t)) / r0;
  return r;
}

/// ρ_ru(τ), τ = −M … M, of centred series: Σ r(t + τ) u(t) / (‖r‖ ‖u‖).
Eigen::VectorXd cross_correlation(const Eigen::VectorXd& r, const Eigen::VectorXd& u, int M) {
  const Eigen::Index N = r.size();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(2 * M + 1);
  const double s = r.norm() * u.norm();
  if (s == 0) return c;
  for (int tau = -M; tau <= M; ++tau) {
    const Eigen::Index n = N - std::abs(tau);
    if (n <= 0) continue;
    c[tau + M] = tau >= 0 ? r.tail(n).dot(u.head(n)) / s : r.head(n).dot(u.tail(n)) / s;
  }
  return c;
}

/// Bartlett's variance factor of a sample correlation (or, with ρ_b ≡ 1, of a mean) between two
/// autocorrelated series: 1 + 2 Σ_{τ≥1} ρ_a(τ) ρ_b(τ), at least 1 (never more optimistic than white).
double bartlett_factor(const Eigen::VectorXd& ra, const Eigen::VectorXd& rb) {
  const Eigen::Index M = std::min(ra.size(), rb.size()) - 1;
  return std::max(1.0, 1.0 + 2.0 * ra.segment(1, M).dot(rb.segment(1, M)));
}

/// x with its least-squares projection on [1, base] removed.
Eigen::VectorXd orthogonal_to(const Eigen::VectorXd& x, const Eigen::VectorXd& base) {
  Eigen::MatrixXd X(x.size(), 2);
  X << Eigen::VectorXd::Ones(x.size()), base;
  return x - X * X.colPivHouseholderQr().solve(x);
}

double slope(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {  // b on a, with intercept
  const Eigen::VectorXd ac = centred(a);
  const double d = ac.squaredNorm();
  return d > 0 ? ac.dot(centred(b)) / d : 0.0;
}

StaticCorrelation static_correlation(const std::string& function, const std::string& signal, const Eigen::VectorXd& f,
                                     const Eigen::VectorXd& r, const Eigen::VectorXd& rho_r, const Eigen::VectorXd& y_model,
                                     int M, double z) {
  StaticCorrelation s;
  s.function = function, s.signal = signal;
  const Eigen::VectorXd g = orthogonal_to(f, y_model);
  const double norm = g.norm() * r.norm();
  if (norm <= 1e-300) return s;
  s.correlation = g.dot(r) / norm;
  s.band = z * std::sqrt(bartlett_factor(rho_r, autocorrelation(g, M)) / static_cast<double>(r.size()));
  s.significant = std::abs(s.correlation) > s.band;
  return s;
}

std::vector<SpectralPeak> spectral_peaks(const Eigen::VectorXd& r, const Eigen::MatrixXd& u, double fs,
                                         const SignatureOptions& o, OutputSignature& out) {
  spectral::WelchOptions w;
  w.segment_length = std::max<Eigen::Index>(16, std::min(o.psd_segment, r.size() / 4));
  const spectral::Spectrum p = spectral::welch_psd(r, fs, w);
  out.psd_frequencies_hz = p.frequencies_hz, out.psd = p.values;
  std::vector<spectral::Spectrum> coh;
  for (Eigen::Index j = 0; j < u.cols(); ++j) coh.push_back(spectral::coherence(u.col(j), r, fs, w));
  std::vector<SpectralPeak> peaks;
  const Eigen::Index n = p.values.size(), half = 25;
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    if (p.values[k] <= p.values[k - 1] || p.values[k] < p.values[k + 1]) continue;
    std::vector<double> around;
    for (Eigen::Index i = std::max<Eigen::Index>(1, k - half); i <= std::min(n - 1, k + half); ++i)
      if (std::abs(i - k) > 1) around.push_back(p.values[i]);  // the peak's own leakage is not background
    if (around.empty()) continue;
    std::nth_element(around.begin(), around.begin() + around.size() / 2, around.end());
    const double background = around[around.size() / 2];
    if (background <= 0 || p.values[k] < o.peak_ratio * background) continue;
    // Parabolic interpolation of the peak on a log scale: a Hann window's main lobe is near-Gaussian.
    const double a = std::log(p.values[k - 1]), b = std::log(p.values[k]), c = std::log(p.values[k + 1]);
    const double shift = (a - 2 * b + c) != 0 ? 0.5 * (a - c) / (a - 2 * b + c) : 0.0;
    SpectralPeak s;
    s.frequency_hz = p.frequencies_hz[k] + shift * (p.frequencies_hz[1] - p.frequencies_hz[0]);
    s.ratio = p.values[k] / background;
    for (const spectral::Spectrum& c2 : coh) s.coherence = std::max(s.coherence, c2.values[k]);
    s.input_coherent = s.coherence > o.coherent;
    peaks.push_back(s);
  }
  std::sort(peaks.begin(), peaks.end(), [](const SpectralPeak& l, const SpectralPeak& r2) { return l.ratio > r2.ratio; });
  if (peaks.size() > 5) peaks.resize(5);
  return peaks;
}

OutputSignature output_signature(int i, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_model,
                                 const std::vector<Eigen::MatrixXd>& filtered, const std::vector<std::string>& in_names,
                                 const std::string& name, double Ts, const SignatureOptions& o) {
  OutputSignature s;
  s.output = name;
  const Eigen::Index N = y.rows();
  s.samples = N;
  const double Nd = static_cast<double>(N), z = o.significance_z;
  const int M = static_cast<int>(std::min<Eigen::Index>(o.max_lag, N / 4));
  const Eigen::VectorXd r_raw = y.col(i) - y_model.col(i), r = centred(r_raw), ym = y_model.col(i);
  s.rms = std::sqrt(r_raw.squaredNorm() / Nd);
  s.output_rms = centred(y.col(i)).norm() / std::sqrt(Nd);
  const Eigen::VectorXd rho = autocorrelation(r, M);
  s.autocorrelation = rho;
  const double sigma = r.norm() / std::sqrt(Nd), factor = bartlett_factor(rho, Eigen::VectorXd::Ones(M + 1));
  s.mean = r_raw.mean();
  s.mean_z = sigma > 0 ? s.mean / (sigma * std::sqrt(factor / Nd)) : 0.0;
  const Eigen::VectorXd t = centred(Eigen::VectorXd::LinSpaced(N, 0.0, (Nd - 1) * Ts));
  s.trend_per_second = t.squaredNorm() > 0 ? t.dot(r) / t.squaredNorm() : 0.0;
  const Eigen::VectorXd detrended = r - s.trend_per_second * t;
  const double se = std::sqrt(detrended.squaredNorm() / Nd * factor / t.squaredNorm());
  s.trend_z = se > 0 ? s.trend_per_second / se : 0.0;
  const int L = std::min(o.whiteness_lags, M);
  s.portmanteau = Nd * rho.segment(1, L).squaredNorm();
  s.portmanteau_threshold = L > 0 ? boost::math::quantile(boost::math::chi_squared(L), 0.99) : 0.0;
  s.white = s.portmanteau < s.portmanteau_threshold;
  for (Eigen::Index j = 0; j < u.cols(); ++j) {
    const Eigen::VectorXd uj = centred(u.col(j));
    const Eigen::VectorXd c = cross_correlation(r, uj, M);
    s.cross_correlation.push_back(c);
    InputCorrelation ic;
    ic.input = in_names[static_cast<size_t>(j)];
    Eigen::Index at = 0;
    c.cwiseAbs().maxCoeff(&at);
    ic.peak = c[at], ic.lag = static_cast<int>(at) - M;
    ic.band = z * std::sqrt(bartlett_factor(rho, autocorrelation(uj, M)) / Nd);
    ic.significant = std::abs(ic.peak) > ic.band;
    s.input_independent = s.input_independent && !ic.significant;
    s.inputs.push_back(ic);
  }
  s.peaks = spectral_peaks(r, u, 1.0 / Ts, o, s);
  const Eigen::ArrayXd a = (ym.array() - ym.mean());
  s.static_functions.push_back(static_correlation("y^2", name, a.square().matrix(), r, rho, ym, M, z));
  s.static_functions.push_back(static_correlation("y^3", name, a.cube().matrix(), r, rho, ym, M, z));
  s.static_functions.push_back(static_correlation("|y|y", name, (a.abs() * a).matrix(), r, rho, ym, M, z));
  s.static_functions.push_back(static_correlation("sign(y)", name, a.sign().matrix(), r, rho, ym, M, z));
  // A gain that varies slowly, (1 + g t) ŷ, leaves g t ŷ in the residual (of ŷ itself, its mean included).
  const Eigen::ArrayXd t_local = Eigen::ArrayXd::LinSpaced(N, 0.0, (Nd - 1) * Ts);
  s.static_functions.push_back(static_correlation("t y", name, (t_local * ym.array()).matrix(), r, rho, ym, M, z));
  for (size_t j = 0; j < filtered.size(); ++j) {
    s.static_functions.push_back(static_correlation("G u^2", in_names[j], filtered[j].col(4 * i), r, rho, ym, M, z));
    s.static_functions.push_back(static_correlation("G u^3", in_names[j], filtered[j].col(4 * i + 1), r, rho, ym, M, z));
    const std::string path = name + " → " + in_names[j];
    s.static_functions.push_back(static_correlation("G y^3", path, filtered[j].col(4 * i + 2), r, rho, ym, M, z));
    s.static_functions.push_back(static_correlation("G |y|y", path, filtered[j].col(4 * i + 3), r, rho, ym, M, z));
  }
  double up = 0, down = 0;
  Eigen::Index n_up = 0, n_down = 0;
  for (Eigen::Index k = 1; k < N; ++k) {
    if (ym[k] > ym[k - 1]) up += r[k], ++n_up;
    else if (ym[k] < ym[k - 1]) down += r[k], ++n_down;
  }
  if (n_up > 0 && n_down > 0) {
    s.direction_difference = up / static_cast<double>(n_up) - down / static_cast<double>(n_down);
    const double sd = sigma * std::sqrt(factor * (1.0 / static_cast<double>(n_up) + 1.0 / static_cast<double>(n_down)));
    s.direction_z = sd > 0 ? s.direction_difference / sd : 0.0;
  }
  stats::RunTestOptions rt;
  if (N >= 10 * rt.segments) {
    try {
      s.run_test = stats::stationarity_test(r_raw, rt);
      s.run_test_done = true;
    } catch (const NumericalFailure&) {  // a segment of an exactly explained record has no spread: nothing to test
    }
  }
  const double cut = stats::median(a.abs().matrix());
  std::vector<Eigen::Index> low, high;
  for (Eigen::Index k = 0; k < N; ++k) (std::abs(a[k]) <= cut ? low : high).push_back(k);
  if (low.size() > 2 && high.size() > 2) {
    const Eigen::VectorXd yc = y.col(i);
    const double sl = slope(ym(low), yc(low)), sh = slope(ym(high), yc(high));
    s.amplitude_gain_ratio = sl != 0 ? sh / sl : 1.0;
  }
  return s;
}

}  // namespace

bool ResidualSignature::explained() const {
  for (const OutputSignature& o : outputs) {
    if (!o.white || !o.input_independent) return false;
    for (const StaticCorrelation& s : o.static_functions)
      if (s.significant) return false;
  }
  return true;
}

ResidualSignature residual_signature(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_model,
                                     const AugmentedModel& model, const std::vector<std::string>& input_names,
                                     const std::vector<std::string>& output_names, double Ts,
                                     const SignatureOptions& options) {
  ResidualSignature sig;
  sig.significance_z = options.significance_z;
  // Through the core from input j to output i (columns 4i … 4i + 3): G u_j², G u_j³ (what an input
  // nonlinearity would add) and G (y_i − ȳ_i)³, G |y_i − ȳ_i|(y_i − ȳ_i) of the measured output (what a
  // restoring force entering where u_j does would add: with the right linear part the residual of a cubic
  // spring is exactly −k G y³, however far the linear simulation is off).
  // A predicting model's core is its predictor (the correction feeds the added signal's effect back).
  std::vector<Eigen::MatrixXd> filtered;
  const lti::StateSpace core = model.response_core();
  std::vector<int> all(static_cast<size_t>(core.num_outputs()));
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  for (Eigen::Index j = 0; j < u.cols(); ++j) {
    const lti::StateSpace g = core.select(all, {static_cast<int>(j)});
    const Eigen::ArrayXd c = u.col(j).array() - u.col(j).mean();
    Eigen::MatrixXd f(u.rows(), 4 * y.cols());
    const Eigen::MatrixXd g2 = lti::lsim(g, c.square().matrix()).y, g3 = lti::lsim(g, c.cube().matrix()).y;
    for (Eigen::Index i = 0; i < y.cols(); ++i) {
      const Eigen::ArrayXd a = y.col(i).array() - y.col(i).mean();
      f.col(4 * i) = g2.col(i), f.col(4 * i + 1) = g3.col(i);
      f.col(4 * i + 2) = lti::lsim(g, a.cube().matrix()).y.col(i);
      f.col(4 * i + 3) = lti::lsim(g, (a.abs() * a).matrix()).y.col(i);
    }
    filtered.push_back(f);
  }
  for (Eigen::Index i = 0; i < y.cols(); ++i)
    sig.outputs.push_back(output_signature(static_cast<int>(i), u, y, y_model, filtered, input_names,
                                           output_names[static_cast<size_t>(i)], Ts, options));
  return sig;
}

nlohmann::json signature_to_json(const ResidualSignature& s) {
  nlohmann::json outs = nlohmann::json::array();
  for (const OutputSignature& o : s.outputs) {
    nlohmann::json inputs = nlohmann::json::array(), peaks = nlohmann::json::array(), statics = nlohmann::json::array();
    for (const InputCorrelation& c : o.inputs)
      inputs.push_back({{"input", c.input}, {"peak", c.peak}, {"lag", c.lag}, {"band", c.band}, {"significant", c.significant}});
    for (const SpectralPeak& p : o.peaks)
      peaks.push_back({{"frequency_hz", p.frequency_hz}, {"ratio", p.ratio}, {"coherence", p.coherence},
                       {"input_coherent", p.input_coherent}});
    for (const StaticCorrelation& c : o.static_functions)
      statics.push_back({{"function", c.function}, {"of", c.signal}, {"correlation", c.correlation}, {"band", c.band},
                         {"significant", c.significant}});
    nlohmann::json j = {{"output", o.output},
                        {"samples", o.samples},
                        {"rms", o.rms},
                        {"mean", o.mean},
                        {"mean_z", o.mean_z},
                        {"trend_per_second", o.trend_per_second},
                        {"trend_z", o.trend_z},
                        {"whiteness", {{"portmanteau", o.portmanteau}, {"threshold", o.portmanteau_threshold}, {"white", o.white}}},
                        {"input_correlation", inputs},
                        {"input_independent", o.input_independent},
                        {"spectral_peaks", peaks},
                        {"static_functions", statics},
                        {"direction", {{"difference", o.direction_difference}, {"z", o.direction_z}}},
                        {"amplitude_gain_ratio", o.amplitude_gain_ratio}};
    if (o.run_test_done) {
      j["run_test"] = {{"votes_stationary", o.run_test.votes_stationary},
                       {"stationary", o.run_test.verdict == stats::StationarityVerdict::Stationary}};
    } else {
      j["run_test"] = nullptr;
    }
    j["autocorrelation"] = std::vector<double>(o.autocorrelation.data(), o.autocorrelation.data() + o.autocorrelation.size());
    nlohmann::json cc = nlohmann::json::array();
    for (const Eigen::VectorXd& c : o.cross_correlation) cc.push_back(std::vector<double>(c.data(), c.data() + c.size()));
    j["cross_correlation"] = cc;
    j["psd"] = {{"frequency_hz", std::vector<double>(o.psd_frequencies_hz.data(), o.psd_frequencies_hz.data() + o.psd_frequencies_hz.size())},
                {"value", std::vector<double>(o.psd.data(), o.psd.data() + o.psd.size())}};
    outs.push_back(j);
  }
  return {{"significance_z", s.significance_z}, {"outputs", outs}, {"explained", s.explained()}};
}

}  // namespace ambstudio::discrepancy
