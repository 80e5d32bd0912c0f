#pragma once
// Row-by-row CSV output for records too long to hold in memory (simulator output), with the same format
// and lossless numbers as write_csv. Rows go to a temporary file that replaces the destination only on
// finish(): an interrupted run leaves no half-written file.
#include <cstdio>
#include <string>
#include <vector>

#include "io/time_series.hpp"

namespace ambstudio::io {

class CsvStreamWriter {
 public:
  /// Opens the temporary file and writes the header of `layout` (names, units, rate; see csv_header).
  /// Throws InvalidInput if it cannot.
  CsvStreamWriter(const std::string& path, const TimeSeries& layout);
  ~CsvStreamWriter();  ///< without finish(): removes the temporary file
  CsvStreamWriter(const CsvStreamWriter&) = delete;
  CsvStreamWriter& operator=(const CsvStreamWriter&) = delete;

  void write(const double* row);
  /// Flushes and renames onto the destination.
  void finish();

 private:
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
  size_t columns_;
  double rate_;
  long rows_ = 0;
};

}  // namespace ambstudio::io
