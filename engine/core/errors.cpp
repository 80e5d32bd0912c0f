#include "core/errors.hpp"

namespace ambstudio {

void require(bool condition, const std::string& where, const std::string& what) {
  if (!condition) throw InvalidInput(where + ": " + what);
}

}  // namespace ambstudio
