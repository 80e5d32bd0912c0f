#pragma once
// Test helper: the message of the InvalidInput that `f` throws, or a marker that no substring check matches.
#include <functional>
#include <string>

#include "core/errors.hpp"

namespace ambstudio::testing {

inline std::string invalid_input_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(no InvalidInput thrown)";
}

}  // namespace ambstudio::testing
