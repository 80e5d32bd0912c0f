#include "io/json_text.hpp"

#include "core/errors.hpp"

namespace ambstudio::io {

nlohmann::json parse_json_text(const std::string& text, const std::string& where) {
  // Deeper documents are refused while parsing: nlohmann's parser is iterative, but dumping and other
  // traversals of a value recurse, and 100,000 levels overflow the stack.
  const auto limit_depth = [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth > kMaxJsonDepth)
      throw InvalidInput(where + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    return true;
  };
  try {
    return nlohmann::json::parse(text, limit_depth);
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidInput(where + ": not valid JSON (" + e.what() + ")");
  } catch (const nlohmann::json::out_of_range& e) {  // e.g. a number beyond double's range (1e999)
    throw InvalidInput(where + ": a number out of range (" + e.what() + ")");
  }
}

}  // namespace ambstudio::io
