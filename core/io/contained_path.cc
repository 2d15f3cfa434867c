#include "core/io/contained_path.h"

#include <filesystem>

namespace sfsat {

Status CheckPathComponent(const std::string& name, const std::string& what) {
  auto refuse = [&](const std::string& why) {
    return Status::Error(what + " '" + name + "': not a plain file name (" + why + ")");
  };
  if (name.empty()) return refuse("empty");
  if (name == "." || name == "..") return refuse("a relative folder reference");
  if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos) {
    return refuse("contains a path separator");
  }
  if (name.find('\0') != std::string::npos) return refuse("contains a NUL character");
  return Status::Ok();
}

Status CheckRelativePathInside(const std::string& relative_path, const std::string& what) {
  auto refuse = [&](const std::string& why) {
    return Status::Error(what + " '" + relative_path + "': leaves its folder (" + why + ")");
  };
  if (relative_path.empty()) return Status::Error(what + ": empty path");
  if (relative_path.find('\0') != std::string::npos) return refuse("contains a NUL character");
  if (relative_path.find('\\') != std::string::npos) return refuse("contains a backslash");
  const std::filesystem::path path(relative_path);
  if (path.is_absolute() || path.has_root_path()) return refuse("an absolute path");
  for (const std::filesystem::path& part : path) {
    if (part == "..") return refuse("a '..' component");
  }
  return Status::Ok();
}

}  // namespace sfsat
