#include "io/csv_stream.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace ambstudio::io {

CsvStreamWriter::CsvStreamWriter(const std::string& path, const TimeSeries& layout)
    : path_(path), columns_(layout.names.size()), rate_(layout.sample_rate_hz) {
  layout.check_layout(path);
  tmp_ = temporary_path_beside(path);
  file_ = std::fopen(tmp_.c_str(), "w");
  if (file_ == nullptr) {
    discard_temporary(tmp_);
    throw InvalidInput(path + ": cannot create file");
  }
  if (std::fputs(csv_header(layout).c_str(), file_) < 0) {
    std::fclose(file_), discard_temporary(tmp_);
    throw InvalidInput(path_ + ": write failed (disk full?)");
  }
}

CsvStreamWriter::~CsvStreamWriter() {
  if (file_) {
    std::fclose(file_);
    discard_temporary(tmp_);
  }
}

void CsvStreamWriter::write(const double* row) {
  std::string line = format_lossless(double(rows_) / rate_);
  for (size_t c = 0; c < columns_; ++c) {
    require(std::isfinite(row[c]), path_, "refusing to write NaN or Inf (row " + std::to_string(rows_ + 1) + ")");
    line.append(",").append(format_lossless(row[c]));
  }
  line += "\n";
  if (std::fputs(line.c_str(), file_) < 0) throw InvalidInput(path_ + ": write failed (disk full?)");
  ++rows_;
}

void CsvStreamWriter::finish() {
  const bool flushed = std::fflush(file_) == 0;
  const bool ok = std::fclose(file_) == 0 && flushed;
  file_ = nullptr;
  if (!ok) {
    discard_temporary(tmp_);
    throw InvalidInput(path_ + ": cannot write file");
  }
  move_into_place(tmp_, path_);
}

}  // namespace ambstudio::io
