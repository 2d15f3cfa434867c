// Paths read from files (camera names, scenario names, glTF URIs) checked to
// stay inside the folder they are resolved against, so a hostile file cannot
// make a reader or writer touch files elsewhere.
#pragma once

#include <string>

#include "core/util/status.h"

namespace sfsat {

// OK when name is usable as one file or folder name inside a base folder: not
// empty, not "." or "..", no '/' or '\\', no NUL. Otherwise an error of the form
// "<what> 'NAME': not a plain file name (...)".
Status CheckPathComponent(const std::string& name, const std::string& what);

// OK when the relative path stays inside its base folder: not empty, not
// absolute, no ".." component, no backslash or NUL. Errors name `what`.
Status CheckRelativePathInside(const std::string& relative_path, const std::string& what);

}  // namespace sfsat
