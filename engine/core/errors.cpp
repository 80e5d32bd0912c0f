#include "core/errors.hpp"

#include "core/message_text.hpp"

namespace ambstudio {

InvalidInput::InvalidInput(const std::string& message) : std::runtime_error(valid_utf8(message)) {}

NumericalFailure::NumericalFailure(const std::string& message) : std::runtime_error(valid_utf8(message)) {}

void require(bool condition, const std::string& where, const std::string& what) {
  if (!condition) throw InvalidInput(where + ": " + what);
}

}  // namespace ambstudio
