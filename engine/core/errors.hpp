#pragma once
// Error types shared by every engine module (DESIGN.md, "Errors"). The CLI maps them to exit codes:
// InvalidInput -> 3, NumericalFailure -> 4.
#include <stdexcept>
#include <string>

namespace ambstudio {

// The messages of both are valid UTF-8: they quote the input, which may not be, and the CLI serialises them
// into JSON (--json), which refuses ill-formed UTF-8. Each byte of an ill-formed sequence becomes U+FFFD.

/// Bad data from outside: a file, a field, a value. The message names where and what was expected.
class InvalidInput : public std::runtime_error {
 public:
  explicit InvalidInput(const std::string& message);
};

/// A computation that cannot produce a meaningful number (singular loop, unstable system, ...).
class NumericalFailure : public std::runtime_error {
 public:
  explicit NumericalFailure(const std::string& message);
};

/// The user cancelled a long computation through its CancellationToken.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

/// Throws InvalidInput(where + ": " + what) unless condition holds.
void require(bool condition, const std::string& where, const std::string& what);

}  // namespace ambstudio
