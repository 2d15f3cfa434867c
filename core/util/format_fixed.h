// Numbers for people: fixed-point text with a given number of decimals
// ("%.*f"), for tables, progress lines and summaries.
#pragma once

#include <string>

namespace sfsat {

std::string FormatFixed(double value, int decimals);

}  // namespace sfsat
