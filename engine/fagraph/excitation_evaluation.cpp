#include "fagraph/excitation_evaluation.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "spectral/fft.hpp"

namespace ambstudio::fagraph {
namespace {

// The region a frequency falls in for one row: 0 A, 1 B, 2 C, 3 D, 4 above what the sweep observed.
int region_of(const BoundaryRow& r, double f) {
  if (r.f_d_hz && f >= *r.f_d_hz) return 3;
  if (!r.f_d_hz && f > r.end_frequency_hz) return 4;
  if (r.f_bc_hz && f >= *r.f_bc_hz) return 2;
  if (r.f_ab_hz && f >= *r.f_ab_hz) return 1;
  return 0;
}

}  // namespace

AmplitudeSpectrum amplitude_spectrum(const signals::Excitation& e) {
  require(e.values.rows() >= 2 && e.sample_rate_hz > 0, "excitation", "needs at least two samples and a rate");
  const Eigen::VectorXd x = e.values.col(0);
  const Eigen::VectorXcd X = spectral::fft_real(x);
  const double n = double(x.size());
  AmplitudeSpectrum s;
  for (Eigen::Index k = 0; k < X.size(); ++k) {
    const bool single = k == 0 || (x.size() % 2 == 0 && k == X.size() - 1);  // DC and Nyquist appear once
    s.frequency_hz.push_back(double(k) * e.sample_rate_hz / n);
    s.amplitude.push_back((single ? 1.0 : 2.0) * std::abs(X(k)) / n);
  }
  return s;
}

ExcitationEvaluation evaluate_excitation(const std::vector<BoundaryRow>& rows, const signals::Excitation& e) {
  require(!rows.empty(), "rows", "the graph has no rows");
  ExcitationEvaluation v;
  v.peak_amplitude = e.values.col(0).cwiseAbs().maxCoeff();
  require(v.peak_amplitude > 0, "excitation", "is zero everywhere");
  const auto at = std::find_if(rows.begin(), rows.end(), [&](const BoundaryRow& r) { return r.amplitude >= v.peak_amplitude; });
  require(at != rows.end(), "excitation",
          "peak " + format_number(v.peak_amplitude) + " lies above the graph's largest amplitude " +
              format_number(rows.back().amplitude) + ": the graph says nothing there");
  v.row = *at;
  const AmplitudeSpectrum s = amplitude_spectrum(e);
  double share[5] = {0, 0, 0, 0, 0}, total = 0;
  for (std::size_t k = 1; k < s.frequency_hz.size(); ++k) {
    const double p = s.amplitude[k] * s.amplitude[k];
    share[region_of(v.row, s.frequency_hz[k])] += p;
    total += p;
  }
  require(total > 0, "excitation", "has no power above DC");
  v.share_a = share[0] / total;
  v.share_b = share[1] / total;
  v.share_c = share[2] / total;
  v.share_d = share[3] / total;
  v.share_unknown = share[4] / total;
  return v;
}

}  // namespace ambstudio::fagraph
