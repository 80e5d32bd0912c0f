#pragma once
// JSON parsing for the engine's file readers (model files, system files, excitation specs): one place
// that turns a syntax error into an InvalidInput naming the source. Engine-internal (nlohmann-json is a
// private dependency of the engine).
#include <nlohmann/json.hpp>
#include <string>

namespace ambstudio::io {

/// Deepest nesting of arrays and objects accepted (our files need 4).
constexpr int kMaxJsonDepth = 64;

/// Parses `text`; throws InvalidInput "<where>: not valid JSON (…)" on a syntax error (ill-formed UTF-8
/// included), and for nesting deeper than kMaxJsonDepth.
nlohmann::json parse_json_text(const std::string& text, const std::string& where);

}  // namespace ambstudio::io
