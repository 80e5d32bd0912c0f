#include "fagraph/two_tone_test.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"

namespace ambstudio::fagraph {
namespace {

void validate(const TwoToneOptions& o) {
  require(std::isfinite(o.tone_amplitude) && o.tone_amplitude > 0, "tone_amplitude", "must be a finite number > 0");
  for (const auto& [f, name] : {std::pair{o.f1_hz, "f1"}, std::pair{o.f2_hz, "f2"}})
    require(std::isfinite(f) && f > 0 && f < o.record_rate_hz / 2, name, "must lie in (0, the Nyquist frequency)");
  require(o.f1_hz != o.f2_hz, "f2", "must differ from f1");
  require(std::isfinite(o.settle_s) && o.settle_s >= 0, "settle", "must be a finite number >= 0");
  require(std::isfinite(o.record_s) && o.record_s > 0, "record", "must be a finite number > 0");
  for (double f : {o.f1_hz, o.f2_hz})
    require(std::abs(f * o.record_s - std::round(f * o.record_s)) < 1e-9, "record",
            "must hold whole periods of both tones (f·record an integer)");
  require(o.order >= 2 && o.order <= 20, "order", "must lie in 2 … 20");
}

Eigen::VectorXd two_tones(const TwoToneOptions& o, Eigen::Index n, double rate) {
  Eigen::VectorXd u(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = double(i) / rate;
    u(i) = o.tone_amplitude * (std::sin(2 * std::numbers::pi * o.f1_hz * t) + std::sin(2 * std::numbers::pi * o.f2_hz * t));
  }
  return u;
}

std::size_t bin_of(const AmplitudeSpectrum& s, double f) {
  return std::size_t(std::lround(f / s.frequency_hz[1]));
}

double power_at(const AmplitudeSpectrum& s, double f) {
  const std::size_t k = bin_of(s, f);
  return k < s.amplitude.size() ? 0.5 * s.amplitude[k] * s.amplitude[k] : 0.0;
}

std::vector<ToneLine> products(const TwoToneOptions& o, const AmplitudeSpectrum& s) {
  std::vector<ToneLine> lines;
  for (int a = 0; a <= o.order; ++a)
    for (int b = -o.order; b <= o.order; ++b) {
      const int sum = a + std::abs(b);
      if (sum < 2 || sum > o.order || (a == 0 && b < 0)) continue;  // ±(a, b) give the same line
      const double f = std::abs(a * o.f1_hz + b * o.f2_hz);
      const std::size_t k = bin_of(s, f);
      if (f <= 0 || k >= s.amplitude.size()) continue;
      lines.push_back({a, b, f, s.amplitude[k]});
    }
  return lines;
}

}  // namespace

TwoToneResult two_tone_test(const amb::SystemParameters& system, const TwoToneOptions& o) {
  validate(o);
  const double rate = o.record_rate_hz;
  amb::SimulationOptions so;
  so.duration = o.settle_s + o.record_s;
  so.output_rate_hz = rate;
  so.signals = {"y"};
  so.point = o.point;
  so.axis = o.axis;
  const Eigen::VectorXd u = two_tones(o, Eigen::Index(std::ceil(so.duration * rate)), rate);
  so.injection = o.axis == amb::InjectionAxis::XY ? Eigen::MatrixXd(u.replicate(1, 2)) : Eigen::MatrixXd(u);
  so.injection_rate_hz = rate;
  so.seed = o.seed;
  so.cancel = o.cancel;
  amb::TimeSeriesSink sink;
  const amb::SimulationSummary summary = amb::simulate(system, so, sink);
  TwoToneResult r;
  r.levitated = summary.levitated;
  const Eigen::VectorXd y = sink.record().signal("y");
  const auto skip = Eigen::Index(std::llround(o.settle_s * rate)), n = Eigen::Index(std::llround(o.record_s * rate));
  require(r.levitated && y.size() >= skip + n, "tone_amplitude",
          "the rotor delevitated during the test (a two-tone test needs a levitated record)");
  signals::Excitation record;
  record.values = y.segment(skip, n).array() - y.segment(skip, n).mean();
  record.sample_rate_hz = rate;
  r.y_spectrum = amplitude_spectrum(record);
  for (std::size_t k = 1; k < r.y_spectrum.amplitude.size(); ++k)
    r.total_power += 0.5 * r.y_spectrum.amplitude[k] * r.y_spectrum.amplitude[k];
  r.input_power = power_at(r.y_spectrum, o.f1_hz) + power_at(r.y_spectrum, o.f2_hz);
  r.nonlinear_fraction = r.total_power > 0 ? (r.total_power - r.input_power) / r.total_power : 0.0;
  r.lines = products(o, r.y_spectrum);
  return r;
}

}  // namespace ambstudio::fagraph
