#pragma once
// MATLAB .mat time series (v5 and v7.3, through libmatio): one real vector per signal, an optional time
// vector "t" in seconds or a scalar "fs" (Hz). An N×k matrix variable M is read as the k signals M_1 … M_k.
// Units: a struct "units" with one char field per signal whose unit is known (units.t = 's', units.y =
// 'm'), read back where present.
#include <memory>
#include <string>
#include <vector>

#include "io/time_series.hpp"

namespace ambstudio::io {

enum class MatVersion { V5, V73 };

/// Throws InvalidInput naming the file and variable for complex, non-numeric or mismatched variables.
/// The time column may also be one column of a matrix variable (e.g. "data_1").
TimeSeries read_mat(const std::string& path, const ReadOptions& options = {});
/// Writes "t", one vector per signal and the units struct, atomically. Signal names must be MATLAB
/// identifiers other than "t" and "units".
void write_mat(const std::string& path, const TimeSeries& ts, MatVersion version = MatVersion::V5);

/// Row-by-row .mat output for records too long to hold in memory (simulator output): a v7.3 (HDF5) file
/// whose vectors "t" and one per signal grow by appending every `chunk_rows` rows, so memory stays at one
/// chunk. Rows go to a temporary file that replaces the destination only on finish().
class MatStreamWriter {
 public:
  /// The columns are those of `layout` (names, units, rate). Throws InvalidInput for names that are not
  /// MATLAB identifiers or a file that cannot be created.
  MatStreamWriter(const std::string& path, const TimeSeries& layout, std::size_t chunk_rows = 65536);
  ~MatStreamWriter();  ///< without finish(): removes the temporary file
  MatStreamWriter(const MatStreamWriter&) = delete;
  MatStreamWriter& operator=(const MatStreamWriter&) = delete;

  /// Throws InvalidInput for NaN or Inf (naming the row).
  void write(const double* row);
  /// Appends the last rows and renames onto the destination.
  void finish();

 private:
  struct File;
  void flush();
  std::string path_, tmp_;
  std::vector<std::string> names_, units_;
  double rate_;
  std::size_t chunk_rows_;
  std::vector<std::vector<double>> columns_;  ///< the pending chunk: t, then one per signal
  long rows_ = 0;
  std::unique_ptr<File> file_;
};

}  // namespace ambstudio::io
