#pragma once
// TimeSeries: uniformly sampled multichannel signals with names and units — the one record type of AMB
// Studio. The simulator writes it (amb::TimeSeriesSink, or streamed to a file), CSV and .mat read and
// write it, figures take their axis labels and scales from its units, identification and discrepancy
// analysis take it as data. Units are per column, as MATLAB's timetable keeps VariableUnits beside
// VariableNames.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace ambstudio::io {

struct TimeSeries {
  std::vector<std::string> names;  ///< one per column of values
  /// One per column: SI unit symbols in ASCII ("m", "m/s", "A", "V", "N", "T", "1" = dimensionless);
  /// "" = not known. Empty vector = no column has a known unit.
  std::vector<std::string> units;
  Eigen::MatrixXd values;          ///< samples × signals
  double sample_rate_hz = 0.0;     ///< uniform sampling rate
  double start_time = 0.0;         ///< time of the first sample [s]

  Eigen::Index samples() const { return values.rows(); }
  /// Column of the named signal; throws InvalidInput listing the available names.
  int column(const std::string& name) const;
  Eigen::VectorXd signal(const std::string& name) const { return values.col(column(name)); }
  /// Unit of the named signal ("" if not known); throws InvalidInput for an unknown name.
  std::string unit(const std::string& name) const;
  /// Columns for several names, in order (samples × names.size()). (Not "signals": a Qt macro.)
  Eigen::MatrixXd columns(const std::vector<std::string>& names) const;
  /// Throws InvalidInput (prefixed by `where`) unless names, units and columns agree in number, the names
  /// are distinct and non-empty, and the rate is positive and finite.
  void check_layout(const std::string& where) const;
};

/// The layout of a record: its columns' names and units and its rate, without samples (what a streaming
/// writer or a sink is given before the rows).
TimeSeries layout_of(std::vector<std::string> names, std::vector<std::string> units, double sample_rate_hz);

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
