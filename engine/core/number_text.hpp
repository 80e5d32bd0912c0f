#pragma once
// Numbers in messages: short and readable (1e+308, not 309 digits; 2.5e-05, not 0.000025).
#include <string>

namespace ambstudio {

/// `v` with `digits` significant digits (printf's %g): "0.2", "1e+308", "-3", "inf", "nan".
std::string format_number(double v, int digits = 6);

}  // namespace ambstudio
