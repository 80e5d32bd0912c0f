#include "io/mat_file.hpp"

#include <H5public.h>
#include <H5Epublic.h>
#include <matio.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <utility>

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

// HDF5 (behind matio's v7.3 files) prints its error stack to stderr and, after a write that failed on a full
// disk, crashes in its exit-time cleanup of the file it could not close. We report failures ourselves and let
// the operating system close what is left at exit. Both must be set before HDF5's first use.
const bool hdf5_quiet = [] {
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  return true;
}();

// Closes the file, reporting a failed close (HDF5 writes its caches out there: a full disk shows here).
void close_checked(MatPtr& mat, const std::string& path) {
  if (Mat_Close(mat.release()) != 0) throw InvalidInput(path + ": cannot write file (closing it failed; disk full?)");
}

// Reopens a written file and checks that every variable is there with `rows` rows: HDF5 does not report every
// failed write on the call that made it, so a file is moved into place only once it reads back.
void verify_written(const std::string& tmp, const std::string& path, const std::vector<std::string>& names,
                    std::size_t rows) {
  MatPtr mat(Mat_Open(tmp.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw InvalidInput(path + ": cannot write file (it does not read back; disk full?)");
  for (const std::string& name : names) {
    VarPtr v(Mat_VarReadInfo(mat.get(), name.c_str()));
    if (!v || v->rank != 2 || v->dims[0] * v->dims[1] != rows)
      throw InvalidInput(path + ": cannot write file (variable '" + name + "' does not read back; disk full?)");
  }
}

std::vector<std::string> with_time(const std::vector<std::string>& names) {
  std::vector<std::string> all{"t"};
  all.insert(all.end(), names.begin(), names.end());
  return all;
}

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

constexpr const char* kUnitsVariable = "units";

// Signals become variables beside "t" and "units": each name must be a MATLAB identifier other than those.
void require_variable_names(const std::string& path, const std::vector<std::string>& names) {
  for (const auto& n : names)
    require(is_identifier(n) && n != "t" && n != kUnitsVariable, path,
            "signal name '" + n + "' is not a valid MATLAB variable name (or is 't' or 'units')");
}

// The text of a char variable (ASCII, stored as 8- or 16-bit characters), or an error naming it.
std::string char_text(const matvar_t* v, const std::string& where) {
  require(v->class_type == MAT_C_CHAR && v->rank == 2, where, "expected a char row (a unit such as 'm')");
  const size_t n = v->dims[0] * v->dims[1];
  std::string text(n, ' ');
  for (size_t i = 0; i < n; ++i) {
    const bool wide = v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16;
    const unsigned c = wide ? static_cast<const uint16_t*>(v->data)[i] : static_cast<const uint8_t*>(v->data)[i];
    require(c < 128, where, "units must be ASCII (e.g. 'um' is written 'm' with a scale, not 'µm')");
    text[i] = static_cast<char>(c);
  }
  return text;
}

// units.<signal> = '<unit>' for every signal whose unit is known, and units.t = 's'.
std::map<std::string, std::string> units_of(const matvar_t* v, const std::string& path) {
  std::map<std::string, std::string> units;
  const std::string where = path + ": variable 'units'";
  require(v->class_type == MAT_C_STRUCT, where, "expected a struct of char fields (units.y = 'm')");
  char* const* fields = Mat_VarGetStructFieldnames(v);
  for (unsigned k = 0; k < Mat_VarGetNumberOfFields(const_cast<matvar_t*>(v)); ++k) {
    const matvar_t* f = Mat_VarGetStructFieldByIndex(const_cast<matvar_t*>(v), k, 0);
    if (f) units[fields[k]] = char_text(f, where + " field '" + fields[k] + "'");
  }
  return units;
}

// Writes the units struct (nothing if no unit is known).
void write_units(mat_t* mat, const std::vector<std::string>& names, const std::vector<std::string>& units,
                 const std::string& path) {
  std::vector<const char*> fields = {"t"};
  std::vector<std::string> values = {"s"};
  for (size_t j = 0; j < units.size(); ++j)
    if (!units[j].empty()) fields.push_back(names[j].c_str()), values.push_back(units[j]);
  if (fields.size() == 1) return;
  size_t one[2] = {1, 1};
  VarPtr s(Mat_VarCreateStruct(kUnitsVariable, 2, one, fields.data(), static_cast<unsigned>(fields.size())));
  if (!s) throw InvalidInput(path + ": creating the units struct failed");
  for (size_t k = 0; k < fields.size(); ++k) {
    size_t dims[2] = {1, values[k].size()};
    matvar_t* c = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, values[k].data(), 0);  // copies
    if (!c) throw InvalidInput(path + ": creating the unit of '" + fields[k] + "' failed");
    Mat_VarSetStructFieldByName(s.get(), fields[k], 0, c);  // the struct owns c now
  }
  if (Mat_VarWrite(mat, s.get(), MAT_COMPRESSION_NONE) != 0) throw InvalidInput(path + ": writing the units struct failed");
}

}  // namespace

TimeSeries read_mat(const std::string& path, const ReadOptions& options) {
  require_regular_file(path);
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw InvalidInput(path + ": cannot open as a MATLAB .mat file (missing, or not v5/v7.3)");
  std::vector<std::pair<std::string, std::vector<double>>> signals;
  std::vector<double> time;
  double fs = 0.0;
  std::map<std::string, std::string> units;
  while (VarPtr v{Mat_VarReadNext(mat.get())}) {
    const std::string name = v->name ? v->name : "";
    const std::string where = path + ": variable '" + name + "'";
    if (name == kUnitsVariable) {
      units = units_of(v.get(), path);
      continue;
    }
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
    if (!units.empty()) ts.units.push_back(units.count(signals[j].first) ? units.at(signals[j].first) : "");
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
            "no time vector '" + options.time_column + "' or rate 'fs' and no sampling rate given: add one, or give "
            "the sampling rate");
    ts.sample_rate_hz = options.rate_hz;
  }
  return ts;
}

void write_mat(const std::string& path, const TimeSeries& ts, MatVersion version) {
  ts.check_layout(path);
  require(static_cast<Eigen::Index>(ts.names.size()) == ts.values.cols(), path, "names and columns differ in number");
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
    write_units(mat.get(), ts.names, ts.units, path);
    close_checked(mat, path);
    verify_written(tmp, path, with_time(ts.names), std::size_t(ts.samples()));
  });
}

struct MatStreamWriter::File {
  MatPtr mat;
};

MatStreamWriter::MatStreamWriter(const std::string& path, const TimeSeries& layout, std::size_t chunk_rows)
    : path_(path), names_(layout.names), units_(layout.units), rate_(layout.sample_rate_hz),
      chunk_rows_(std::max<std::size_t>(1, chunk_rows)), columns_(layout.names.size() + 1),
      file_(std::make_unique<File>()) {
  layout.check_layout(path);
  require_variable_names(path, names_);
  tmp_ = temporary_path_beside(path);
  file_->mat.reset(Mat_CreateVer(tmp_.c_str(), nullptr, MAT_FT_MAT73));
  if (!file_->mat) {
    discard_temporary(tmp_);
    throw InvalidInput(path + ": cannot create .mat file (v7.3)");
  }
}

MatStreamWriter::~MatStreamWriter() {
  if (tmp_.empty()) return;  // finished
  file_->mat.reset();
  discard_temporary(tmp_);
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
  write_units(file_->mat.get(), names_, units_, path_);
  close_checked(file_->mat, path_);
  verify_written(tmp_, path_, with_time(names_), std::size_t(rows_));
  move_into_place(std::exchange(tmp_, std::string()), path_);
}

}  // namespace ambstudio::io
