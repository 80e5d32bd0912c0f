#pragma once
// MATLAB .mat time series (v5 and v7.3, through libmatio): one real vector per signal, an optional time
// vector "t" in seconds or a scalar "fs" (Hz). An N×k matrix variable M is read as the k signals M_1 … M_k.
#include <string>

#include "io/time_series.hpp"

namespace ambstudio::io {

enum class MatVersion { V5, V73 };

/// Throws InvalidInput naming the file and variable for complex, non-numeric or mismatched variables.
/// The time column may also be one column of a matrix variable (e.g. "data_1").
TimeSeries read_mat(const std::string& path, const ReadOptions& options = {});
/// Writes "t" and one vector per signal, atomically. Signal names must be MATLAB identifiers.
void write_mat(const std::string& path, const TimeSeries& ts, MatVersion version = MatVersion::V5);

}  // namespace ambstudio::io
