#pragma once
// What every fuzz target shares: the line between an expected, documented error and a finding. A target
// runs the entry point under test inside expect_documented(); InvalidInput and NumericalFailure are the
// engine's documented errors (core/errors.hpp) and end the input quietly, provided their message can be
// serialised as the CLI does (--json). Anything else escapes to libFuzzer (or the replay main) as a crash.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "amb/system_parameters.hpp"
#include "core/errors.hpp"

namespace ambstudio::fuzz {

/// Reports a broken promise of the API on stderr and aborts, so that libFuzzer saves the input.
[[noreturn]] void finding(const std::string& what);

/// A documented error's message must be non-empty and serialisable into the CLI's JSON report.
void check_message(const char* message);

/// Runs `parse`; returns true if it returned, false after a documented error with a sound message.
template <class F>
bool expect_documented(F&& parse) {
  try {
    parse();
    return true;
  } catch (const InvalidInput& e) {
    check_message(e.what());
  } catch (const NumericalFailure& e) {
    check_message(e.what());
  }
  return false;
}

void check_finite(double x, const std::string& what);

/// load_system validates every key of a system it returns: each number is finite.
void check_system(const amb::SystemParameters& p);

/// The readers under test that only take a path get the input through this file, named uniquely per
/// process (ctest and libFuzzer's -jobs run several at once) and removed when it goes out of scope.
class TempFile {
 public:
  TempFile(const std::uint8_t* data, std::size_t size, const std::string& suffix);
  ~TempFile();
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace ambstudio::fuzz
