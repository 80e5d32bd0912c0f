#include "core/number_text.hpp"

#include <cstdio>

namespace ambstudio {

std::string format_number(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

bool is_valid_utf8(std::string_view text) {
  for (std::size_t k = 0; k < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    // Sequence length and the smallest code point it may encode (anything less is overlong).
    const int length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || k + length > text.size()) return false;
    char32_t code = length == 1 ? c : c & (0x7F >> length);
    for (int i = 1; i < length; ++i) {
      const unsigned char d = static_cast<unsigned char>(text[k + i]);
      if ((d >> 6) != 0x2) return false;
      code = (code << 6) | (d & 0x3F);
    }
    constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kSmallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    k += length;
  }
  return true;
}

}  // namespace ambstudio
