#pragma once
// TimeSeries: uniformly sampled multichannel signals with names, the unit of exchange between the
// simulator, the data files and identification.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace ambstudio::io {

struct TimeSeries {
  std::vector<std::string> names;  ///< one per column of values
  Eigen::MatrixXd values;          ///< samples × signals
  double sample_rate_hz = 0.0;     ///< uniform sampling rate
  double start_time = 0.0;         ///< time of the first sample, seconds

  Eigen::Index samples() const { return values.rows(); }
  /// Column of the named signal; throws InvalidInput listing the available names.
  int column(const std::string& name) const;
  Eigen::VectorXd signal(const std::string& name) const { return values.col(column(name)); }
  /// Columns for several names, in order (samples × names.size()). (Not "signals": a Qt macro.)
  Eigen::MatrixXd columns(const std::vector<std::string>& names) const;
};

/// Checks that `t` is uniformly spaced (steps within 1e-6 relative of the mean) and returns its rate.
/// Throws InvalidInput describing the spread of steps otherwise, since the LTI tools assume uniform sampling.
double uniform_rate_of(const std::vector<double>& t, const std::string& where);

struct ReadOptions {
  /// Sampling rate for files without a time column; 0 = the file must have one.
  double rate_hz = 0.0;
  /// Name of the time column (seconds). It must be uniformly sampled; it is not returned as a signal.
  std::string time_column = "t";
};

/// Reads .csv or .mat by extension.
TimeSeries read_time_series(const std::string& path, const ReadOptions& options = {});
/// Writes .csv or .mat (v5; call write_mat for v7.3) by extension, atomically.
void write_time_series(const std::string& path, const TimeSeries& ts);

}  // namespace ambstudio::io
