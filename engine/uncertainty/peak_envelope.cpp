#include "uncertainty/peak_envelope.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace ambstudio::uncertainty {

Eigen::VectorXd magnitude_db(const MagnitudeData& data) {
  return data.magnitude.unaryExpr([](double m) { return 20.0 * std::log10(m); });
}

namespace {

// Steps 2 and 4: sample k lies in interval ⌊intervals·(ln f_k − ln f_0)/(ln f_N − ln f_0)⌋ (the last sample in the
// last interval); the highest sample of each non-empty interval, ascending.
std::vector<Eigen::Index> interval_peaks(const MagnitudeData& data, const Eigen::VectorXd& db, int intervals) {
  std::string what = "must be at least 1, is ";
  what += std::to_string(intervals);
  require(intervals >= 1, "peaks", what);
  const Eigen::Index n = db.size();
  const double lo = std::log(data.frequency_hz(0)), hi = std::log(data.frequency_hz(n - 1));
  std::vector<Eigen::Index> peaks;
  Eigen::Index k = 0;
  for (int i = 0; i < intervals; ++i) {
    Eigen::Index best = -1;
    for (; k < n; ++k) {
      const int interval = std::min(intervals - 1, static_cast<int>(intervals * (std::log(data.frequency_hz(k)) - lo) / (hi - lo)));
      if (interval > i) break;
      if (best < 0 || db(k) > db(best)) best = k;
    }
    if (best >= 0) peaks.push_back(best);
  }
  return peaks;
}

// Straight lines in dB over log frequency through the given samples (ascending), constant beyond the outer ones.
Eigen::VectorXd joined(const MagnitudeData& data, const Eigen::VectorXd& db, const std::vector<Eigen::Index>& peaks) {
  const Eigen::Index n = db.size();
  Eigen::VectorXd curve(n);
  curve.head(peaks.front() + 1).setConstant(db(peaks.front()));
  curve.tail(n - peaks.back()).setConstant(db(peaks.back()));
  for (std::size_t p = 0; p + 1 < peaks.size(); ++p) {
    const Eigen::Index a = peaks[p], b = peaks[p + 1];
    const double la = std::log(data.frequency_hz(a)), lb = std::log(data.frequency_hz(b));
    for (Eigen::Index j = a; j <= b; ++j) curve(j) = db(a) + (db(b) - db(a)) * (std::log(data.frequency_hz(j)) - la) / (lb - la);
  }
  return curve;
}

}  // namespace

PeakEnvelope peak_envelope(const MagnitudeData& data, int intervals) {
  const Eigen::VectorXd db = magnitude_db(data);  // step 1
  PeakEnvelope e;
  e.peaks.push_back(0);  // step 3: the first sample
  for (const Eigen::Index p : interval_peaks(data, db, intervals))  // steps 2 and 4
    if (p > e.peaks.back()) e.peaks.push_back(p);
  if (e.peaks.back() != db.size() - 1) e.peaks.push_back(db.size() - 1);  // step 3: the last sample
  e.db = joined(data, db, e.peaks);  // step 5
  return e;
}

Eigen::VectorXd upper_envelope(const MagnitudeData& data, int intervals) {
  const Eigen::VectorXd db = magnitude_db(data);
  return joined(data, db, interval_peaks(data, db, intervals)).cwiseMax(db);
}

}  // namespace ambstudio::uncertainty
