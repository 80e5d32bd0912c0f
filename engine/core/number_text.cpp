#include "core/number_text.hpp"

#include <cstdio>

namespace ambstudio {

std::string format_number(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

}  // namespace ambstudio
