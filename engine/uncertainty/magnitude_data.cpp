#include "uncertainty/magnitude_data.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "io/time_series.hpp"

namespace ambstudio::uncertainty {
namespace {

std::string sample_text(Eigen::Index k) {
  std::string s = "sample ";
  s += std::to_string(k);
  return s;
}

bool has_column(const io::TimeSeries& ts, const std::string& name) {
  return std::find(ts.names.begin(), ts.names.end(), name) != ts.names.end();
}

}  // namespace

void check_magnitude_data(const MagnitudeData& data, const std::string& where) {
  const Eigen::Index n = data.frequency_hz.size();
  require(data.magnitude.size() == n, where,
          "frequency_hz and magnitude differ in length (" + std::to_string(n) + " and " +
              std::to_string(data.magnitude.size()) + ")");
  require(n >= 3, where, "needs at least 3 samples, has " + std::to_string(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    const double f = data.frequency_hz(k), m = data.magnitude(k);
    const std::string at = where + ": " + sample_text(k);
    require(std::isfinite(f) && f > 0, at, "frequency_hz is " + format_number(f) + ", expected a finite number > 0");
    require(k == 0 || f > data.frequency_hz(k - 1), at,
            "frequency_hz " + format_number(f, 10) + " does not increase (previous " +
                format_number(data.frequency_hz(k - 1), 10) + "): expected strictly increasing frequencies");
    require(std::isfinite(m) && m > 0, at + " (" + format_number(f) + " Hz)",
            "magnitude is " + format_number(m) + ", expected a finite number > 0");
  }
}

MagnitudeData read_magnitude_data(const std::string& path) {
  io::ReadOptions options;
  options.rate_hz = 1.0;  // an ETFE has no time column; the rate is not used
  const io::TimeSeries ts = io::read_time_series(path, options);
  require(has_column(ts, "frequency_hz"), path, "no column 'frequency_hz' (an ETFE file has frequency_hz and magnitude, or frequency_hz, re and im)");
  MagnitudeData data;
  data.frequency_hz = ts.signal("frequency_hz");
  if (has_column(ts, "magnitude")) {
    data.magnitude = ts.signal("magnitude");
  } else {
    require(has_column(ts, "re") && has_column(ts, "im"), path,
            "no column 'magnitude', nor 're' and 'im' (an ETFE file has frequency_hz and magnitude, or frequency_hz, re and im)");
    const Eigen::VectorXd re = ts.signal("re"), im = ts.signal("im");
    data.magnitude = re.binaryExpr(im, [](double a, double b) { return std::hypot(a, b); });
  }
  check_magnitude_data(data, path);
  return data;
}

}  // namespace ambstudio::uncertainty
