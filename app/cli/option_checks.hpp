#pragma once
// CLI11 validators shared by the commands: a number option's value must be finite (CLI11's PositiveNumber
// lets NaN through, since NaN <= 0 is false), so that `--duration nan` is a usage error (exit 2), not a
// request that fails later.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

namespace ambstudio::cli {

/// A finite number > 0.
inline CLI::Validator finite_positive() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v <= 0)
          return "'" + text + "' is not a finite number > 0";
        return "";
      },
      "FINITE>0");
}

/// A finite number in [lo, hi] (CLI11's Range lets NaN through too).
inline CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v < lo || v > hi)
          return "'" + text + "' is not a finite number in " + CLI::detail::to_string(lo) + " … " + CLI::detail::to_string(hi);
        return "";
      },
      "FINITE in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]");
}

/// A whole number 0 … 2^64 − 1, digits only (a seed: "-1" and overflowing values are refused, not wrapped).
inline CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || error != std::errc() || end != text.data() + text.size())
          return "'" + text + "' is not a whole number from 0 to 18446744073709551615";
        return "";
      },
      "UINT64");
}

/// A model order 1 … 200, or auto (identify, discrepancy).
inline CLI::Validator order_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text == "auto") return "";
        int v = 0;
        if (!CLI::detail::lexical_cast(text, v) || v < 1 || v > 200) return "'" + text + "' is not auto or an order 1 … 200";
        return "";
      },
      "N|auto");
}

/// A value that is not empty (e.g. --excitation '').
inline CLI::Validator non_empty() {
  return CLI::Validator([](std::string& text) { return text.empty() ? std::string("must not be empty") : std::string(); },
                        "TEXT");
}

}  // namespace ambstudio::cli
