// CSV time series (io/csv.hpp), parsed from memory. A parsed series must pass its own layout check and
// hold only finite numbers, as parse_csv promises (NaN/Inf are refused, the rate comes from a uniform
// time column or the options).
#include <string>

#include "fuzz_support.hpp"
#include "io/csv.hpp"

namespace {

void check(const ambstudio::io::TimeSeries& ts) {
  using ambstudio::fuzz::finding;
  try {
    ts.check_layout("fuzz");
  } catch (const ambstudio::InvalidInput& e) {
    finding(std::string("parse_csv returned a series its own layout check refuses: ") + e.what());
  }
  if (ts.samples() < 1 || ts.values.cols() < 1) finding("parse_csv returned no samples or no signal");
  if (!ts.values.allFinite()) finding("parse_csv returned a non-finite value");
  ambstudio::fuzz::check_finite(ts.start_time, "the start time");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A fallback rate lets files without a time column through to the end as well.
  ambstudio::io::ReadOptions options;
  options.rate_hz = 1000;
  ambstudio::io::TimeSeries ts;
  if (ambstudio::fuzz::expect_documented([&] { ts = ambstudio::io::parse_csv(text, "fuzz.csv", options); })) check(ts);
  return 0;
}
