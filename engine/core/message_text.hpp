#pragma once
// Text in messages: numbers short and readable (1e+308, not 309 digits; 2.5e-05, not 0.000025), and UTF-8
// checked or repaired, since messages quote input that may not be UTF-8 and end up in JSON, which holds
// nothing else.
#include <string>
#include <string_view>
#include <vector>

namespace ambstudio {

/// `v` with `digits` significant digits (printf's %g): "0.2", "1e+308", "-3", "inf", "nan".
std::string format_number(double v, int digits = 6);

/// The items separated by ", " (a list of names in a message): "a, b, c"; "" for none.
std::string joined(const std::vector<std::string>& items);

/// Whether `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF).
bool is_valid_utf8(std::string_view text);

/// `text` with every byte of an ill-formed sequence replaced by U+FFFD (what InvalidInput and
/// NumericalFailure do to their messages).
std::string valid_utf8(std::string_view text);

}  // namespace ambstudio
