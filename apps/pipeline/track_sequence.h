// `sfsat track` as a library call, shared by the track command and the demo:
// build the tracker options from their sources (defaults, config file, shorthand
// flags, --set, --init), read the model and the sequence, track, and write
// everything of docs/track_format.md (TrackResult files, BVH, overlays).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/pipeline/option_sources.h"
#include "core/track/track_result.h"
#include "core/util/status.h"
#include "tracker/track/tracker_options.h"

namespace sfsat {

// `--init oracle`: start from the true state of the first frame (metrics/track/true_state.h).
inline constexpr const char* kOracleInit = "oracle";

struct TrackRunOptions {
  std::string model;     // model directory (docs/model_format.md)
  std::string sequence;  // sequence directory
  std::string output;    // output directory
  int first_frame = 0;
  int last_frame = -1;    // -1: the sequence's last frame
  OptionSources options;  // TrackerOptions keys (docs/tracking.md)
  // Initial state: a state.csv (its first row), one CSV row, or kOracleInit.
  std::string init_file;
  std::vector<int> overlay_frames;  // empty: first, middle, last
  std::string overlay_camera;       // name or index; empty: the first camera
  bool quiet = false;               // no progress on stderr
  bool force = false;               // replace a non-empty output that is not a track output
};

// The shorthand flags of `sfsat track`, each a name for keys of TrackerOptions.
struct TrackShorthandFlags {
  bool no_backward = false;      // alignment.use_backward = false
  bool no_forward = false;       // alignment.use_forward = false
  bool no_color = false;         // alignment.use_color = false
  bool no_silhouette = false;    // alignment.use_silhouette = false
  double tau = -1;               // alignment.tau (when >= 0)
  bool all_at_once = false;      // hierarchy.enabled = false
  bool no_remedy = false;        // remedy.enabled = false
  bool joint_limits = false;     // priors.joint_limits = true
  bool velocity_limits = false;  // priors.angular_velocity_limits = true
  bool ground_contact = false;   // priors.foot_ground_contact = true
  // When > 0: parallelism.num_threads, alignment.num_threads and every
  // sfs.*.num_threads.
  int threads = 0;
};
// The keys the set flags stand for (OptionSources::flags).
nlohmann::json TrackShorthandKeys(const TrackShorthandFlags& flags);

// The tracker options of a run: the sources applied to the defaults, then the
// --init file's state. Errors name the source and the key.
StatusOr<TrackerOptions> TrackerOptionsOfRun(const TrackRunOptions& options);

// The options table of docs/tracking.md ("## Options"): every TrackerOptions key
// with its default, unit and meaning (`sfsat track --options-table`).
std::string TrackOptionsTable();

StatusOr<TrackResult> RunTrack(const TrackRunOptions& options);

}  // namespace sfsat
