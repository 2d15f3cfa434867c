// Output folders written as a whole.
//
// A command that writes a folder prepares it with OutputFolder::Prepare, writes
// every file into path() (a staging folder "<target>.partial-<pid>" beside the
// target) and calls Commit(), which writes the completion marker
// sfsat_output.json last and renames the staging folder over the target. So a
// target holds either the previous complete output or the new complete one,
// never a mixture, and no file of an earlier run survives a re-run. A run that
// is interrupted leaves its staging folder behind; readers given the target
// then report an incomplete output, and the next run removes the leftover.
//
// The marker, {"format": "sfsat-output", "kind": K, "complete": true,
// "files": [...]}, names the kind of output ("sequence", "model", "track", ...)
// and lists the folder's files (relative, sorted), so it is byte-identical for
// identical outputs.
//
// Prepare refuses a target that is, lies inside, or contains one of the
// command's input paths or the current folder, and a non-empty folder that is
// not an earlier output of the same kind unless force is set. Two runs writing
// one target at once are not supported: the later one removes the earlier one's
// staging folder.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

inline constexpr const char* kOutputMarkerFile = "sfsat_output.json";
inline constexpr const char* kOutputMarkerFormat = "sfsat-output";

struct OutputFolderOptions {
  // Kind written in the marker and required of a non-empty target, e.g. "sequence".
  std::string kind;
  // Paths the command reads (folders or files). The target may be none of
  // them, lie inside none of them and contain none of them.
  std::vector<std::string> inputs;
  // Replace a non-empty target that is not an earlier output of this kind.
  bool force = false;
};

// OK when path is none of inputs, lies inside none of them and contains none of
// them (after resolving ".", ".." and symbolic links); otherwise an error naming
// both. For outputs that are single files as well as folders.
Status CheckOutsideInputs(const std::string& path, const std::vector<std::string>& inputs);

// The checks of Prepare without creating anything: the target path is not
// empty, is not an input, does not lie inside or contain one, does not contain
// the current folder, and is missing,
// an empty folder, an earlier output of options.kind, or options.force is set.
Status CheckOutputTarget(const std::string& target, const OutputFolderOptions& options);

class OutputFolder {
 public:
  // Runs CheckOutputTarget, removes staging folders that interrupted runs left
  // beside the target, and creates a fresh staging folder.
  static StatusOr<OutputFolder> Prepare(const std::string& target,
                                        const OutputFolderOptions& options);
  // The staging folder every file is written into.
  const std::string& path() const { return staging_; }
  const std::string& target() const { return target_; }
  // Writes the marker into the staging folder, then replaces the target by it.
  Status Commit();

 private:
  std::string target_;
  std::string staging_;
  std::string kind_;
};

// An output folder holding one JSON file (file_name, e.g. "metrics.json"):
// Prepare, write, Commit.
Status WriteJsonOutputFolder(const std::string& target, const OutputFolderOptions& options,
                             const std::string& file_name, const nlohmann::json& json);

// Writes dir/sfsat_output.json (through a temporary file and a rename) listing
// every file now under dir. Called last, when the folder is complete.
Status WriteOutputMarker(const std::string& dir, const std::string& kind);

// OK when dir holds a complete output of the given kind (its marker). Otherwise
// an error that says the folder is incomplete or of another kind, e.g.
//   "m: incomplete model folder (no sfsat_output.json: its writer did not
//    finish); write it again".
Status CheckCompleteOutput(const std::string& dir, const std::string& kind);

// When dir does not exist but an interrupted run left its staging folder beside
// it, an error saying the output is incomplete; OK otherwise. Readers call it
// before reporting a missing file of dir.
Status CheckNotInterrupted(const std::string& dir, const std::string& what);

}  // namespace sfsat
