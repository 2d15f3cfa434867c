// Whole text files in and out, with errors that name the path.
#pragma once

#include <string>

#include "core/util/status.h"

namespace sfsat {

// Writes text to path (binary, truncating).
Status WriteTextFile(const std::string& path, const std::string& text);
// Reads a whole file.
StatusOr<std::string> ReadTextFile(const std::string& path);

}  // namespace sfsat
