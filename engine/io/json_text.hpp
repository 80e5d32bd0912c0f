#pragma once
// JSON parsing for the engine's file readers (model files, system files, excitation specs): one place
// that turns a syntax error into an InvalidInput naming the source. Engine-internal (nlohmann-json is a
// private dependency of the engine).
#include <nlohmann/json.hpp>
#include <string>

namespace ambstudio::io {

/// Parses `text`; throws InvalidInput "<where>: not valid JSON (…)" on a syntax error.
nlohmann::json parse_json_text(const std::string& text, const std::string& where);

}  // namespace ambstudio::io
