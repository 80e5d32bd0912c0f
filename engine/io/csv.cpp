#include "io/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string_view>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "io/atomic_file.hpp"

namespace ambstudio::io {
namespace {

constexpr std::string_view kUnitsComment = "# units: ";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

struct Field {
  std::string text;
  size_t column;  // 1-based character position
};

std::vector<Field> split_fields(const std::string& line) {
  std::vector<Field> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    const std::string raw = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    out.push_back({trim(raw), start + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return s.substr(1, s.size() - 2);
  return s;
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* b = s.data();
  if (*b == '+') ++b;
  const auto [ptr, ec] = std::from_chars(b, s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size();
}

}  // namespace

std::string format_lossless(double x) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, ptr);
}

TimeSeries parse_csv(const std::string& text, const std::string& where, const ReadOptions& options) {
  // A UTF-8 byte-order mark (spreadsheet exports) is not part of the first column's name.
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  std::istringstream in(text.rfind(kBom, 0) == 0 ? text.substr(kBom.size()) : text);
  std::string line;
  size_t lineno = 0;
  std::vector<std::string> header, units;
  size_t units_line = 0;
  std::vector<std::vector<double>> rows;
  auto at = [&](size_t col) { return where + ":" + std::to_string(lineno) + ":" + std::to_string(col); };
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.rfind(kUnitsComment, 0) == 0) {
      require(header.empty(), at(1), "the units line must come before the header row");
      for (const auto& f : split_fields(t.substr(kUnitsComment.size()))) units.push_back(unquote(f.text));
      for (const auto& u : units)
        require(std::all_of(u.begin(), u.end(), [](char c) { return c > 0 && c < 127; }), at(1),
                "units must be ASCII SI symbols (m, A, V, …), got '" + u + "'");
      units_line = lineno;
    }
    if (t.empty() || t[0] == '#') continue;
    auto fields = split_fields(line);
    // Some exporters end every line with a comma (e.g. the Silverbox benchmark files): drop that empty field.
    if (fields.size() > 1 && fields.back().text.empty() && (header.empty() || fields.size() == header.size() + 1))
      fields.pop_back();
    if (header.empty()) {
      for (const auto& f : fields) {
        const std::string name = unquote(f.text);
        double dummy;
        require(!name.empty(), at(f.column), "empty column name in the header row");
        require(is_valid_utf8(name), at(f.column), "the column name is not UTF-8 text");
        require(!parse_double(name, dummy), at(f.column),
                "header row expected (signal names), found the number '" + name + "'");
        for (const auto& h : header) require(h != name, at(f.column), "duplicate column name '" + name + "'");
        header.push_back(name);
      }
      continue;
    }
    require(fields.size() == header.size(), at(1),
            "row has " + std::to_string(fields.size()) + " fields, expected " + std::to_string(header.size()));
    std::vector<double> row(fields.size());
    for (size_t j = 0; j < fields.size(); ++j) {
      require(parse_double(fields[j].text, row[j]), at(fields[j].column),
              "column '" + header[j] + "': '" + fields[j].text + "' is not a number");
      require(std::isfinite(row[j]), at(fields[j].column), "column '" + header[j] + "': NaN or Inf is not allowed");
    }
    rows.push_back(std::move(row));
  }
  require(!header.empty(), where, "empty file (expected a header row and data rows)");
  require(units.empty() || units.size() == header.size(), where + ":" + std::to_string(units_line),
          "the units comment has " + std::to_string(units.size()) + " entries, the header " +
              std::to_string(header.size()) + " columns");
  require(!rows.empty(), where, "no data rows after the header");

  TimeSeries ts;
  int tcol = -1;
  for (size_t j = 0; j < header.size(); ++j)
    if (header[j] == options.time_column) tcol = static_cast<int>(j);
  for (size_t j = 0; j < header.size(); ++j)
    if (int(j) != tcol) {
      ts.names.push_back(header[j]);
      if (!units.empty()) ts.units.push_back(units[j]);
    }
  require(!ts.names.empty(), where, "no signal columns besides the time column '" + options.time_column + "'");
  ts.values.resize(rows.size(), ts.names.size());
  std::vector<double> time;
  for (size_t i = 0; i < rows.size(); ++i) {
    int k = 0;
    for (size_t j = 0; j < rows[i].size(); ++j) {
      if (int(j) == tcol)
        time.push_back(rows[i][j]);
      else
        ts.values(i, k++) = rows[i][j];
    }
  }
  if (tcol >= 0) {
    ts.sample_rate_hz = uniform_rate_of(time, where + ": column '" + options.time_column + "'");
    ts.start_time = time.front();
  } else {
    require(options.rate_hz > 0 && std::isfinite(options.rate_hz), where,
            "no time column '" + options.time_column + "' and no sampling rate given: add a time column in seconds, "
            "or give the sampling rate");
    ts.sample_rate_hz = options.rate_hz;
  }
  return ts;
}

TimeSeries read_csv(const std::string& path, const ReadOptions& options) {
  return parse_csv(read_text_file(path), path, options);
}

std::string csv_header(const TimeSeries& layout) {
  std::string out;
  if (std::any_of(layout.units.begin(), layout.units.end(), [](const std::string& u) { return !u.empty(); })) {
    out = std::string(kUnitsComment) + "s";
    for (const auto& u : layout.units) out.append(",").append(u);
    out += "\n";
  }
  out += "t";
  for (const auto& n : layout.names) out.append(",").append(n);
  return out + "\n";
}

void write_csv(const std::string& path, const TimeSeries& ts) {
  ts.check_layout(path);
  require(static_cast<Eigen::Index>(ts.names.size()) == ts.values.cols(), path, "names and columns differ in number");
  require(ts.values.allFinite(), path, "refusing to write NaN or Inf values");
  std::string out = csv_header(ts);
  for (Eigen::Index i = 0; i < ts.samples(); ++i) {
    out += format_lossless(ts.start_time + double(i) / ts.sample_rate_hz);
    for (Eigen::Index j = 0; j < ts.values.cols(); ++j) out.append(",").append(format_lossless(ts.values(i, j)));
    out += "\n";
  }
  write_text_atomically(path, out);
}

}  // namespace ambstudio::io
