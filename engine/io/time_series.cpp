#include "io/time_series.hpp"

#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/mat_file.hpp"

namespace ambstudio::io {

int TimeSeries::column(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  throw InvalidInput("no signal named '" + name + "' (available: " + all + ")");
}

std::string TimeSeries::unit(const std::string& name) const {
  const int c = column(name);
  return units.empty() ? std::string() : units[c];
}

void TimeSeries::check_layout(const std::string& where) const {
  require(sample_rate_hz > 0 && std::isfinite(sample_rate_hz), where, "time series has no sampling rate");
  require(units.empty() || units.size() == names.size(), where,
          std::to_string(units.size()) + " units for " + std::to_string(names.size()) + " signals");
  require(values.size() == 0 || values.cols() == static_cast<Eigen::Index>(names.size()), where,
          "names and columns differ in number");
  for (size_t i = 0; i < names.size(); ++i) {
    require(!names[i].empty(), where, "signal " + std::to_string(i + 1) + " has no name");
    for (size_t j = 0; j < i; ++j) require(names[j] != names[i], where, "duplicate signal name '" + names[i] + "'");
  }
}

TimeSeries layout_of(std::vector<std::string> names, std::vector<std::string> units, double sample_rate_hz) {
  TimeSeries ts;
  ts.names = std::move(names), ts.units = std::move(units), ts.sample_rate_hz = sample_rate_hz;
  return ts;
}

Eigen::MatrixXd TimeSeries::columns(const std::vector<std::string>& wanted) const {
  Eigen::MatrixXd m(samples(), wanted.size());
  for (size_t j = 0; j < wanted.size(); ++j) m.col(j) = values.col(column(wanted[j]));
  return m;
}

double uniform_rate_of(const std::vector<double>& t, const std::string& where) {
  require(t.size() >= 2, where, "a time column needs at least two samples");
  const double mean = (t.back() - t.front()) / double(t.size() - 1);
  require(mean > 0, where, "time column must increase");
  // Steps so large (from ±1e308) or small (subnormal) that the step or the rate is not a finite number.
  require(std::isfinite(mean) && std::isfinite(1.0 / mean), where, "time steps out of range (no finite sampling rate)");
  double lo = mean, hi = mean, ss = 0;
  for (size_t i = 1; i < t.size(); ++i) {
    const double d = t[i] - t[i - 1];
    lo = std::min(lo, d), hi = std::max(hi, d), ss += (d - mean) * (d - mean);
  }
  if (hi - mean > 1e-6 * mean || mean - lo > 1e-6 * mean) {
    std::ostringstream msg;
    msg << "time column is not uniformly sampled (mean step " << mean << " s, s.d. "
        << std::sqrt(ss / double(t.size() - 1)) << " s, min " << lo << " s, max " << hi
        << " s); resample the data to a uniform rate first";
    throw InvalidInput(where + ": " + msg.str());
  }
  return 1.0 / mean;
}

TimeSeries read_time_series(const std::string& path, const ReadOptions& options) {
  const std::string ext = extension_of(path);
  if (ext == "csv" || ext == "txt") return read_csv(path, options);
  if (ext == "mat") return read_mat(path, options);
  throw InvalidInput(path + ": unknown data file type '." + ext + "' (expected .csv or .mat)");
}

void write_time_series(const std::string& path, const TimeSeries& ts) {
  const std::string ext = extension_of(path);
  if (ext == "csv") return write_csv(path, ts);
  if (ext == "mat") return write_mat(path, ts);
  throw InvalidInput(path + ": unknown data file type '." + ext + "' (expected .csv or .mat)");
}

}  // namespace ambstudio::io
