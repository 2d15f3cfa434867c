#include "core/io/output_folder.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/io/json_fields.h"
#include "core/io/text_file.h"

namespace sfsat {
namespace fs = std::filesystem;

namespace {

constexpr const char* kStagingInfix = ".partial-";
constexpr const char* kReplacedInfix = ".replaced-";

// The absolute path with "." and ".." resolved and symbolic links of the
// existing part followed, so two spellings of one folder compare equal.
fs::path CanonicalPath(const std::string& path) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) canonical = fs::path(path).lexically_normal();
  // "a/b/" and "a/b" name the same folder.
  if (!canonical.has_filename() && canonical.has_parent_path() &&
      canonical != canonical.root_path())
    canonical = canonical.parent_path();
  return canonical;
}

// True when inner is outer or lies inside it.
bool IsSameOrInside(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// The target's name and its parent folder, both resolved (CanonicalPath).
std::pair<fs::path, std::string> ParentAndName(const std::string& target) {
  const fs::path canonical = CanonicalPath(target);
  return {canonical.parent_path(), canonical.filename().string()};
}

// Folders beside target left by interrupted runs: "<name>.partial-<pid>" and
// "<name>.replaced-<pid>".
std::vector<fs::path> LeftoverFolders(const std::string& target) {
  const auto [parent, name] = ParentAndName(target);
  std::vector<fs::path> leftovers;
  std::error_code ec;
  fs::directory_iterator it(parent, ec);
  if (ec) return leftovers;
  for (const fs::directory_entry& entry : it) {
    const std::string file = entry.path().filename().string();
    for (const std::string infix : {kStagingInfix, kReplacedInfix}) {
      if (file.rfind(name + infix, 0) == 0 && entry.is_directory(ec)) {
        leftovers.push_back(entry.path());
      }
    }
  }
  std::sort(leftovers.begin(), leftovers.end());
  return leftovers;
}

// The marker of dir, or an error when it is missing or malformed.
StatusOr<nlohmann::json> ReadMarker(const std::string& dir) {
  const std::string path = (fs::path(dir) / kOutputMarkerFile).string();
  if (!IsRegularFile(path)) return Status::Error(path + ": missing");
  SFSAT_ASSIGN_OR_RETURN(nlohmann::json marker, ReadJsonFile(path));
  if (!marker.is_object() || marker.value("format", "") != kOutputMarkerFormat ||
      !marker.contains("kind") || !marker["kind"].is_string()) {
    return Status::Error(path + ": expected format \"" + std::string(kOutputMarkerFormat) +
                         "\" with a string field 'kind'");
  }
  return marker;
}

bool IsEmptyFolder(const std::string& dir) {
  std::error_code ec;
  return fs::is_empty(dir, ec) && !ec;
}

}  // namespace

Status CheckOutsideInputs(const std::string& path, const std::vector<std::string>& inputs) {
  const fs::path canonical_path = CanonicalPath(path);
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    const fs::path canonical_input = CanonicalPath(input);
    if (IsSameOrInside(canonical_path, canonical_input)) {
      return Status::Error(path + ": the output is or lies inside the input " + input +
                           "; write the output elsewhere");
    }
    if (IsSameOrInside(canonical_input, canonical_path)) {
      return Status::Error(path + ": the output contains the input " + input +
                           "; write the output elsewhere");
    }
  }
  return Status::Ok();
}

Status CheckOutputTarget(const std::string& target, const OutputFolderOptions& options) {
  if (target.empty()) return Status::Error("empty output folder path");
  const fs::path canonical_target = CanonicalPath(target);
  if (canonical_target == canonical_target.root_path()) {
    return Status::Error(target + ": cannot write an output over the root folder");
  }
  SFSAT_RETURN_IF_ERROR(CheckOutsideInputs(target, options.inputs));
  // Replacing the target removes it, and with it everything below.
  std::error_code cwd_error;
  const fs::path cwd = fs::current_path(cwd_error);
  if (!cwd_error && IsSameOrInside(CanonicalPath(cwd.string()), canonical_target)) {
    return Status::Error(target +
                         ": the output folder contains the current folder; write the "
                         "output elsewhere");
  }
  std::error_code ec;
  const fs::file_status status = fs::status(target, ec);
  if (status.type() == fs::file_type::not_found) return Status::Ok();
  if (status.type() != fs::file_type::directory) {
    return Status::Error(target + ": exists and is not a folder");
  }
  if (IsEmptyFolder(target) || options.force) return Status::Ok();
  auto marker = ReadMarker(target);
  if (marker.ok() && (*marker)["kind"].get<std::string>() == options.kind) return Status::Ok();
  const std::string found = marker.ok()
                                ? "an sfsat " + (*marker)["kind"].get<std::string>() + " output"
                                : "not an sfsat output (no " + std::string(kOutputMarkerFile) + ")";
  return Status::Error(target + ": folder is not empty and is " + found + ", not a " +
                       options.kind + " output; pass --force to replace it");
}

StatusOr<OutputFolder> OutputFolder::Prepare(const std::string& target,
                                             const OutputFolderOptions& options) {
  SFSAT_RETURN_IF_ERROR(CheckOutputTarget(target, options));
  std::error_code ec;
  for (const fs::path& leftover : LeftoverFolders(target)) {
    fs::remove_all(leftover, ec);
    if (ec) return Status::Error(leftover.string() + ": cannot remove: " + ec.message());
  }
  const auto [parent, name] = ParentAndName(target);
  fs::create_directories(parent, ec);
  if (ec) return Status::Error(parent.string() + ": cannot create directory: " + ec.message());
  OutputFolder folder;
  folder.target_ = target;
  folder.kind_ = options.kind;
  folder.staging_ = (parent / (name + kStagingInfix + std::to_string(getpid()))).string();
  fs::create_directory(folder.staging_, ec);
  if (ec) return Status::Error(folder.staging_ + ": cannot create directory: " + ec.message());
  return folder;
}

Status OutputFolder::Commit() {
  SFSAT_RETURN_IF_ERROR(WriteOutputMarker(staging_, kind_));
  std::error_code ec;
  const auto [parent, name] = ParentAndName(target_);
  const fs::path replaced = parent / (name + kReplacedInfix + std::to_string(getpid()));
  const bool had_target = fs::exists(target_, ec);
  if (had_target) {
    fs::rename(target_, replaced, ec);
    if (ec)
      return Status::Error(target_ + ": cannot move the previous output aside: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    const std::string message = target_ + ": cannot rename " + staging_ + " to it: " + ec.message();
    if (had_target) fs::rename(replaced, target_, ec);
    return Status::Error(message);
  }
  if (had_target) {
    fs::remove_all(replaced, ec);
    if (ec) return Status::Error(replaced.string() + ": cannot remove: " + ec.message());
  }
  return Status::Ok();
}

Status WriteJsonOutputFolder(const std::string& target, const OutputFolderOptions& options,
                             const std::string& file_name, const nlohmann::json& json) {
  SFSAT_ASSIGN_OR_RETURN(OutputFolder folder, OutputFolder::Prepare(target, options));
  SFSAT_RETURN_IF_ERROR(
      WriteTextFile((fs::path(folder.path()) / file_name).string(), JsonText(json) + "\n"));
  return folder.Commit();
}

Status WriteOutputMarker(const std::string& dir, const std::string& kind) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string relative = fs::relative(it->path(), dir, ec).generic_string();
    if (relative != kOutputMarkerFile) files.push_back(relative);
  }
  if (ec) return Status::Error(dir + ": cannot list files: " + ec.message());
  std::sort(files.begin(), files.end());
  nlohmann::json marker;
  marker["format"] = kOutputMarkerFormat;
  marker["kind"] = kind;
  marker["complete"] = true;
  marker["files"] = files;
  return WriteTextFileAtomically((fs::path(dir) / kOutputMarkerFile).string(),
                                 JsonText(marker) + "\n");
}

Status CheckCompleteOutput(const std::string& dir, const std::string& kind) {
  SFSAT_RETURN_IF_ERROR(CheckNotInterrupted(dir, kind));
  SFSAT_RETURN_IF_ERROR(CheckFolder(dir, kind));
  auto marker = ReadMarker(dir);
  if (!marker.ok()) {
    return Status::Error(dir + ": incomplete " + kind + " folder (no valid " + kOutputMarkerFile +
                         ": its writer did not finish); write it again");
  }
  const std::string found = (*marker)["kind"].get<std::string>();
  if (found != kind) {
    return Status::Error(dir + ": holds an sfsat " + found + " output, expected a " + kind);
  }
  const nlohmann::json& complete = (*marker)["complete"];
  if (!complete.is_boolean() || !complete.get<bool>()) {
    return Status::Error(dir + ": incomplete " + kind + " folder (" + kOutputMarkerFile +
                         " does not say complete); write it again");
  }
  return Status::Ok();
}

Status CheckNotInterrupted(const std::string& dir, const std::string& what) {
  std::error_code ec;
  if (dir.empty() || fs::exists(dir, ec)) return Status::Ok();
  const std::vector<fs::path> leftovers = LeftoverFolders(dir);
  if (leftovers.empty()) return Status::Ok();
  return Status::Error(dir + ": incomplete " + what + " (its writer was interrupted and left " +
                       leftovers.front().string() + "); run the command again");
}

}  // namespace sfsat
