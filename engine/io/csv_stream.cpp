#include "io/csv_stream.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace ambstudio::io {

CsvStreamWriter::CsvStreamWriter(const std::string& path, const std::vector<std::string>& names, double rate_hz)
    : path_(path), tmp_(temporary_path_beside(path)), columns_(names.size()), rate_(rate_hz) {
  file_ = std::fopen(tmp_.c_str(), "w");
  require(file_ != nullptr, path, "cannot create file");
  std::string header = "t";
  for (const auto& n : names) header += "," + n;
  header += "\n";
  std::fputs(header.c_str(), file_);
}

CsvStreamWriter::~CsvStreamWriter() {
  if (file_) {
    std::fclose(file_);
    std::remove(tmp_.c_str());
  }
}

void CsvStreamWriter::write(const double* row) {
  std::string line = format_lossless(double(rows_) / rate_);
  for (size_t c = 0; c < columns_; ++c) {
    require(std::isfinite(row[c]), path_, "refusing to write NaN or Inf (row " + std::to_string(rows_ + 1) + ")");
    line += "," + format_lossless(row[c]);
  }
  line += "\n";
  if (std::fputs(line.c_str(), file_) < 0) throw InvalidInput(path_ + ": write failed (disk full?)");
  ++rows_;
}

void CsvStreamWriter::finish() {
  const bool ok = std::fflush(file_) == 0;
  std::fclose(file_);
  file_ = nullptr;
  if (!ok) {
    std::remove(tmp_.c_str());
    throw InvalidInput(path_ + ": cannot write file");
  }
  move_into_place(tmp_, path_);
}

}  // namespace ambstudio::io
