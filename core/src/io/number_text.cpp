#include "uavplan/io/number_text.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace uavplan::io {

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[48];
  // Plain decimals where a person would write them (10000, not 1e+04)...
  if (v == 0 || (std::abs(v) >= 1e-4 && std::abs(v) < 1e15)) {
    for (int decimals = 0; decimals <= 20; ++decimals) {
      std::snprintf(text, sizeof text, "%.*f", decimals, v);
      if (std::strtod(text, nullptr) == v) return text;
    }
  }
  // ... and the exponent where they would not (1e+308, not 309 digits).
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

std::string metres_text(double metres) {
  if (!std::isfinite(metres)) return number_text(metres);
  return number_text(std::round(metres * 1000) / 1000 + 0.0);  // + 0.0: -0 is 0
}

}  // namespace uavplan::io
