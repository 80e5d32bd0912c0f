#include "io/json_text.hpp"

#include "core/errors.hpp"

namespace ambstudio::io {

nlohmann::json parse_json_text(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidInput(where + ": not valid JSON (" + e.what() + ")");
  } catch (const nlohmann::json::out_of_range& e) {  // e.g. a number beyond double's range (1e999)
    throw InvalidInput(where + ": a number out of range (" + e.what() + ")");
  }
}

}  // namespace ambstudio::io
