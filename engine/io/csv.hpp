#pragma once
// CSV time series: a header row of signal names, '#' comment lines, one sample per row, an optional
// time column "t" in seconds. Units go in a comment line before the header, one per header column:
// "# units: s,m,A" (other readers skip it as a comment). Numbers are written in the shortest form that
// reads back bit-exactly.
#include <string>

#include "io/time_series.hpp"

namespace ambstudio::io {

/// Throws InvalidInput with "file:line:column" for malformed numbers, ragged rows, NaN/Inf, missing
/// header, empty files and non-uniform time columns.
TimeSeries read_csv(const std::string& path, const ReadOptions& options = {});
/// Parses CSV text; `where` names the source in error messages.
TimeSeries parse_csv(const std::string& text, const std::string& where, const ReadOptions& options = {});

/// Writes a "t" column followed by the signals, atomically.
void write_csv(const std::string& path, const TimeSeries& ts);

/// The lines before the data rows that write_csv writes for this layout: the units comment (if any unit
/// is known) and the header row "t,name1,…", each ending in a newline.
std::string csv_header(const TimeSeries& layout);

/// Shortest decimal representation of x that parses back to the same double.
std::string format_lossless(double x);

}  // namespace ambstudio::io
