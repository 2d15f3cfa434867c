#include "core/io/text_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace sfsat {

namespace fs = std::filesystem;

Status CheckRegularFile(const std::string& path) {
  if (path.empty()) return Status::Error("empty file path");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) {
    return Status::Error(path + ": not found (no such file)");
  }
  if (ec) return Status::Error(path + ": cannot access (" + ec.message() + ")");
  switch (status.type()) {
    case fs::file_type::regular:
      return Status::Ok();
    case fs::file_type::directory:
      return Status::Error(path + ": is a directory, expected a file");
    case fs::file_type::character:
    case fs::file_type::block:
      return Status::Error(path + ": is a device, expected a regular file");
    case fs::file_type::fifo:
    case fs::file_type::socket:
      return Status::Error(path + ": is a pipe or socket, expected a regular file");
    default:
      return Status::Error(path + ": not a regular file");
  }
}

Status CheckNotSpecialFile(const std::string& path) {
  std::error_code ec;
  if (!path.empty() && fs::status(path, ec).type() == fs::file_type::not_found) {
    return Status::Ok();
  }
  return CheckRegularFile(path);
}

Status CheckFolder(const std::string& path, const std::string& what) {
  const std::string expected = "a " + what + " folder";
  if (path.empty()) return Status::Error("empty path, expected " + expected);
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::directory) return Status::Ok();
  if (status.type() == fs::file_type::not_found) {
    return Status::Error(path + ": not found (expected " + expected + ")");
  }
  if (ec) return Status::Error(path + ": cannot access (" + ec.message() + ")");
  if (status.type() == fs::file_type::regular) {
    return Status::Error(path + ": is a file, expected " + expected);
  }
  return Status::Error(path + ": not a folder, expected " + expected);
}

bool IsRegularFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

bool IsDirectory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

namespace {

// Writes text to file, naming `shown` in errors. Closing is checked too: a
// short or failed write (a full disk, a file size limit) is an error.
Status WriteWholeFile(const std::string& file, const std::string& shown, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return Status::Error(shown + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) return Status::Error(shown + ": write failed (disk full?)");
  return Status::Ok();
}

}  // namespace

Status WriteTextFile(const std::string& path, const std::string& text) {
  return WriteWholeFile(path, path, text);
}

Status WriteTextFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  if (const Status written = WriteWholeFile(tmp, path, text); !written.ok()) {
    fs::remove(tmp, ec);
    return written;
  }
  fs::rename(tmp, path, ec);
  if (ec) return Status::Error(path + ": cannot rename from " + tmp + ": " + ec.message());
  return Status::Ok();
}

StatusOr<std::string> ReadTextFile(const std::string& path) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open (missing or unreadable file)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": read failed");
  return buffer.str();
}

}  // namespace sfsat
