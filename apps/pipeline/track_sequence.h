// `sfsat track` as a library call, shared by the track command and the demo:
// read the model and the sequence, build the tracker options from defaults, a
// config file and key=value overrides, track, and write everything of
// docs/track_format.md (TrackResult files, BVH, overlays).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/track/track_result.h"
#include "core/util/status.h"

namespace sfsat {

struct TrackRunOptions {
  std::string model;     // model directory (docs/model_format.md)
  std::string sequence;  // sequence directory
  std::string output;    // output directory
  int first_frame = 0;
  int last_frame = -1;  // -1: the sequence's last frame
  std::string config_file;            // JSON or YAML object of tracker option keys
  std::vector<std::string> settings;  // "alignment.use_backward=false", applied last
  nlohmann::json overrides = nlohmann::json::object();  // applied before settings
  std::string init_file;  // initial state: a state.csv (its first row) or one CSV row
  std::vector<int> overlay_frames;  // empty: first, middle, last
  std::string overlay_camera;       // name or index; empty: the first camera
  bool quiet = false;               // no progress on stderr
};

// Parses "a.b.c=value" (value as JSON when it parses, else a string) into a
// nested object merged into *j. Errors name the setting.
Status ApplySetting(const std::string& setting, nlohmann::json* j);
// Reads a JSON or YAML file (by content: JSON when it starts with '{') as JSON.
StatusOr<nlohmann::json> ReadConfigFile(const std::string& path);

StatusOr<TrackResult> RunTrack(const TrackRunOptions& options);

}  // namespace sfsat
