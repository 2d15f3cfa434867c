#include "core/util/format_fixed.h"

#include <cstdio>

namespace sfsat {

std::string FormatFixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

}  // namespace sfsat
