#include "io/mat_file.hpp"

#include <matio.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"

namespace ambstudio::io {
namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

template <class T>
void copy_as_double(const void* data, size_t n, std::vector<double>& out) {
  const T* p = static_cast<const T*>(data);
  out.assign(p, p + n);
}

// Numeric contents of a real variable as doubles (column-major), or an error naming it.
std::vector<double> numeric_data(const matvar_t* v, const std::string& where) {
  require(!v->isComplex, where, "complex variables are not time series");
  const size_t n = v->nbytes / std::max<size_t>(1, Mat_SizeOf(v->data_type));
  std::vector<double> out;
  switch (v->data_type) {
    case MAT_T_DOUBLE: copy_as_double<double>(v->data, n, out); break;
    case MAT_T_SINGLE: copy_as_double<float>(v->data, n, out); break;
    case MAT_T_INT8: copy_as_double<int8_t>(v->data, n, out); break;
    case MAT_T_UINT8: copy_as_double<uint8_t>(v->data, n, out); break;
    case MAT_T_INT16: copy_as_double<int16_t>(v->data, n, out); break;
    case MAT_T_UINT16: copy_as_double<uint16_t>(v->data, n, out); break;
    case MAT_T_INT32: copy_as_double<int32_t>(v->data, n, out); break;
    case MAT_T_UINT32: copy_as_double<uint32_t>(v->data, n, out); break;
    case MAT_T_INT64: copy_as_double<int64_t>(v->data, n, out); break;
    case MAT_T_UINT64: copy_as_double<uint64_t>(v->data, n, out); break;
    default: throw InvalidInput(where + ": unsupported numeric storage type");
  }
  for (double x : out) require(std::isfinite(x), where, "contains NaN or Inf");
  return out;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return s.size() <= 63;
}

// Signals become variables beside "t": each name must be a MATLAB identifier other than "t".
void require_variable_names(const std::string& path, const std::vector<std::string>& names) {
  for (const auto& n : names)
    require(is_identifier(n) && n != "t", path, "signal name '" + n + "' is not a valid MATLAB variable name");
}

}  // namespace

TimeSeries read_mat(const std::string& path, const ReadOptions& options) {
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw InvalidInput(path + ": cannot open as a MATLAB .mat file (missing, or not v5/v7.3)");
  std::vector<std::pair<std::string, std::vector<double>>> signals;
  std::vector<double> time;
  double fs = 0.0;
  while (VarPtr v{Mat_VarReadNext(mat.get())}) {
    const std::string name = v->name ? v->name : "";
    const std::string where = path + ": variable '" + name + "'";
    const bool numeric = v->class_type >= MAT_C_DOUBLE && v->class_type <= MAT_C_UINT64;
    require(numeric && v->rank == 2, where, "expected a real numeric vector or matrix");
    const size_t rows = v->dims[0], cols = v->dims[1];
    const auto data = numeric_data(v.get(), where);
    if (rows * cols == 1 && (name == "fs" || name == "rate_hz")) {
      fs = data[0];
    } else if (rows * cols == 1) {
      throw InvalidInput(where + ": a scalar, expected a signal vector (or 'fs' for the sampling rate)");
    } else if (rows == 1 || cols == 1) {
      signals.emplace_back(name, data);
    } else {
      // A samples × channels matrix: split into columns (samples along the longer dimension).
      const bool by_column = rows >= cols;
      const size_t n = by_column ? rows : cols, k = by_column ? cols : rows;
      for (size_t c = 0; c < k; ++c) {
        std::vector<double> col(n);
        for (size_t i = 0; i < n; ++i) col[i] = by_column ? data[c * rows + i] : data[i * rows + c];
        signals.emplace_back(name + "_" + std::to_string(c + 1), std::move(col));
      }
    }
  }
  for (auto it = signals.begin(); it != signals.end(); ++it)
    if (it->first == options.time_column) {
      time = std::move(it->second);
      signals.erase(it);
      break;
    }
  require(!signals.empty(), path, "no signal variables found");
  const size_t n = signals.front().second.size();
  for (const auto& [name, s] : signals)
    require(s.size() == n, path + ": variable '" + name + "'",
            "has " + std::to_string(s.size()) + " samples, expected " + std::to_string(n) + " like '" +
                signals.front().first + "'");
  TimeSeries ts;
  ts.values.resize(n, signals.size());
  for (size_t j = 0; j < signals.size(); ++j) {
    ts.names.push_back(signals[j].first);
    ts.values.col(j) = Eigen::Map<const Eigen::VectorXd>(signals[j].second.data(), n);
  }
  if (!time.empty()) {
    const std::string where = path + ": time variable '" + options.time_column + "'";
    require(time.size() == n, where, "length differs from the signals");
    ts.sample_rate_hz = uniform_rate_of(time, where);
    ts.start_time = time.front();
  } else if (fs > 0) {
    ts.sample_rate_hz = fs;
  } else {
    require(options.rate_hz > 0 && std::isfinite(options.rate_hz), path,
            "no time vector '" + options.time_column + "' or rate 'fs'; give the sampling rate (--rate HZ)");
    ts.sample_rate_hz = options.rate_hz;
  }
  return ts;
}

void write_mat(const std::string& path, const TimeSeries& ts, MatVersion version) {
  require(ts.sample_rate_hz > 0, path, "time series has no sampling rate");
  require(ts.values.allFinite(), path, "refusing to write NaN or Inf values");
  require_variable_names(path, ts.names);
  write_atomically(path, [&](const std::string& tmp) {
    MatPtr mat(Mat_CreateVer(tmp.c_str(), nullptr, version == MatVersion::V73 ? MAT_FT_MAT73 : MAT_FT_MAT5));
    if (!mat) throw InvalidInput(path + ": cannot create .mat file");
    auto put = [&](const std::string& name, std::vector<double> data) {
      size_t dims[2] = {data.size(), 1};
      VarPtr v(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), MAT_F_DONT_COPY_DATA));
      if (!v || Mat_VarWrite(mat.get(), v.get(), MAT_COMPRESSION_NONE) != 0)
        throw InvalidInput(path + ": writing variable '" + name + "' failed");
    };
    std::vector<double> t(ts.samples());
    for (Eigen::Index i = 0; i < ts.samples(); ++i) t[i] = ts.start_time + double(i) / ts.sample_rate_hz;
    put("t", t);
    for (size_t j = 0; j < ts.names.size(); ++j) {
      const Eigen::VectorXd c = ts.values.col(j);
      put(ts.names[j], std::vector<double>(c.data(), c.data() + c.size()));
    }
  });
}

struct MatStreamWriter::File {
  MatPtr mat;
};

MatStreamWriter::MatStreamWriter(const std::string& path, const std::vector<std::string>& names, double rate_hz,
                                 std::size_t chunk_rows)
    : path_(path), names_(names), rate_(rate_hz), chunk_rows_(std::max<std::size_t>(1, chunk_rows)),
      columns_(names.size() + 1), file_(std::make_unique<File>()) {
  require(rate_hz > 0 && std::isfinite(rate_hz), path, "time series has no sampling rate");
  require_variable_names(path, names);
  tmp_ = temporary_path_beside(path);
  file_->mat.reset(Mat_CreateVer(tmp_.c_str(), nullptr, MAT_FT_MAT73));
  if (!file_->mat) throw InvalidInput(path + ": cannot create .mat file (v7.3)");
}

MatStreamWriter::~MatStreamWriter() {
  if (!file_->mat) return;
  file_->mat.reset();
  std::remove(tmp_.c_str());
}

void MatStreamWriter::write(const double* row) {
  for (std::size_t c = 0; c < names_.size(); ++c)
    require(std::isfinite(row[c]), path_, "refusing to write NaN or Inf (row " + std::to_string(rows_ + 1) + ", '" + names_[c] + "')");
  columns_[0].push_back(double(rows_) / rate_);
  for (std::size_t c = 0; c < names_.size(); ++c) columns_[c + 1].push_back(row[c]);
  ++rows_;
  if (columns_[0].size() >= chunk_rows_) flush();
}

// Appends the pending chunk to every variable along its first dimension (the first chunk creates them).
void MatStreamWriter::flush() {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const std::string& name = c == 0 ? std::string("t") : names_[c - 1];
    size_t dims[2] = {columns_[c].size(), 1};
    VarPtr v(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, columns_[c].data(), MAT_F_DONT_COPY_DATA));
    if (!v || Mat_VarWriteAppend(file_->mat.get(), v.get(), MAT_COMPRESSION_NONE, 1) != 0)
      throw InvalidInput(path_ + ": appending to variable '" + name + "' failed");
    columns_[c].clear();
  }
}

void MatStreamWriter::finish() {
  if (!columns_[0].empty() || rows_ == 0) flush();
  file_->mat.reset();  // closes the file
  move_into_place(tmp_, path_);
}

}  // namespace ambstudio::io
