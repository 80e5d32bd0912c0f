#include "ident/identification_data.hpp"

#include <charconv>
#include <cmath>

#include "core/errors.hpp"
#include "spectral/decimate.hpp"

namespace ambstudio::ident {
namespace {

std::string range_text(const SampleRange& r) { return std::to_string(r.begin) + ":" + std::to_string(r.end); }

std::string signal_name(const std::vector<std::string>& names, Eigen::Index i) {
  return i < static_cast<Eigen::Index>(names.size()) ? "'" + names[i] + "'" : std::to_string(i + 1);
}

Eigen::Index parse_index(const std::string& text, const std::string& where) {
  long long v = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  require(!text.empty() && error == std::errc() && end == text.data() + text.size() && v >= 0, where,
          "'" + text + "' is not a sample index (a whole number ≥ 0)");
  return static_cast<Eigen::Index>(v);
}

void check_range(const SampleRange& r, Eigen::Index samples, const std::string& what) {
  require(r.end > r.begin, what + " range " + range_text(r), "is empty (end must be greater than begin)");
  require(r.end <= samples, what + " range " + range_text(r),
          "reaches beyond the record's " + std::to_string(samples) + " samples");
}

void remove_trend(Eigen::MatrixXd& x, Detrend how) {
  const Eigen::Index n = x.rows();
  if (how == Detrend::Mean) {
    x.rowwise() -= x.colwise().mean();
    return;
  }
  Eigen::MatrixXd T(n, 2);
  T.col(0).setOnes();
  T.col(1) = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
  x -= T * T.colPivHouseholderQr().solve(x);
}

}  // namespace

IdentificationData data_from_record(const io::TimeSeries& record, const std::vector<std::string>& inputs,
                                    const std::vector<std::string>& outputs) {
  return {record.columns(inputs), record.columns(outputs), 1.0 / record.sample_rate_hz, inputs, outputs};
}

IdentificationData IdentificationData::slice(Eigen::Index begin, Eigen::Index end) const {
  IdentificationData d = *this;
  d.u = u.middleRows(begin, end - begin);
  d.y = y.middleRows(begin, end - begin);
  return d;
}

SampleRange parse_sample_range(const std::string& text, const std::string& where) {
  const auto colon = text.find(':');
  require(colon != std::string::npos, where, "'" + text + "' is not a sample range A:B (0-based, end exclusive)");
  return {parse_index(text.substr(0, colon), where), parse_index(text.substr(colon + 1), where)};
}

DataSplit split_by_fraction(Eigen::Index samples, double fraction) {
  require(std::isfinite(fraction) && fraction > 0 && fraction < 1, "split",
          "the estimation fraction must lie strictly between 0 and 1");
  const auto k = static_cast<Eigen::Index>(std::floor(fraction * static_cast<double>(samples)));
  const DataSplit s{{0, k}, {k, samples}};
  check_split(s, samples);
  return s;
}

void check_split(const DataSplit& s, Eigen::Index samples) {
  check_range(s.estimation, samples, "estimation");
  check_range(s.validation, samples, "validation");
  require(s.estimation.end <= s.validation.begin || s.validation.end <= s.estimation.begin,
          "estimation range " + range_text(s.estimation) + " and validation range " + range_text(s.validation),
          "overlap: validation data must not have been used for estimation");
}

void check_identification_data(const IdentificationData& d, Eigen::Index min_samples, const std::string& where) {
  require(d.y.cols() >= 1, where, "needs at least one output");
  require(d.u.cols() >= 1, where, "needs at least one input");
  require(d.u.rows() == d.y.rows(), where, "inputs and outputs have different numbers of samples");
  require(std::isfinite(d.Ts) && d.Ts > 0, where, "the sampling period must be finite and > 0");
  for (Eigen::Index c = 0; c < d.u.cols(); ++c)
    require(d.u.col(c).allFinite(), where, "input " + signal_name(d.input_names, c) + " contains NaN or Inf");
  for (Eigen::Index c = 0; c < d.y.cols(); ++c)
    require(d.y.col(c).allFinite(), where, "output " + signal_name(d.output_names, c) + " contains NaN or Inf");
  require(d.samples() >= min_samples, where,
          std::to_string(d.samples()) + " samples are too few: this estimate has more parameters than that; it needs at least " +
              std::to_string(min_samples));
  for (Eigen::Index c = 0; c < d.u.cols(); ++c)
    require(d.u.col(c).maxCoeff() > d.u.col(c).minCoeff(), where,
            "input " + signal_name(d.input_names, c) + " is constant: it is not persistently exciting");
}

void detrend(IdentificationData& d, Detrend how) {
  if (how == Detrend::None) return;
  require(d.samples() >= 2, "detrend", "needs at least two samples");
  remove_trend(d.u, how);
  remove_trend(d.y, how);
}

IdentificationData decimate(const IdentificationData& d, int factor, Eigen::Index* first_sample) {
  require(factor >= 1, "decimate", "the factor must be a whole number ≥ 1");
  if (first_sample) *first_sample = 0;
  if (factor == 1) return d;
  Eigen::MatrixXd both(d.samples(), d.u.cols() + d.y.cols());
  both << d.u, d.y;
  const spectral::DecimationResult r = spectral::decimate(both, 1.0 / d.Ts, factor);
  IdentificationData out = d;
  out.u = r.values.leftCols(d.u.cols());
  out.y = r.values.rightCols(d.y.cols());
  out.Ts = d.Ts * factor;
  if (first_sample) *first_sample = r.first_sample;
  return out;
}

double samples_per_switching_period(double switching_frequency_hz, double sample_rate_hz, int factor) {
  require(switching_frequency_hz > 0 && sample_rate_hz > 0 && factor >= 1, "samples_per_switching_period",
          "frequencies must be > 0 and the factor ≥ 1");
  return sample_rate_hz / factor / switching_frequency_hz;
}

std::string sample_range_text(const SampleRange& r) {
  std::string text = std::to_string(r.begin);
  text += ':';
  text += std::to_string(r.end);
  return text;
}

}  // namespace ambstudio::ident
