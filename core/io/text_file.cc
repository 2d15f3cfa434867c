#include "core/io/text_file.h"

#include <fstream>
#include <sstream>

namespace sfsat {

Status WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::Error(path + ": cannot open for writing");
  out << text;
  out.flush();
  if (!out) return Status::Error(path + ": write failed");
  return Status::Ok();
}

StatusOr<std::string> ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open (missing or unreadable file)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": read failed");
  return buffer.str();
}

}  // namespace sfsat
