// sfsat track MODEL SEQUENCE -o DIR: articulated tracking with silhouettes and
// color (tracker/track/sequence_tracker.h); writes docs/track_format.md. Every
// tracker option has a key (docs/tracking.md): give them in --config FILE
// (JSON or YAML) or as --set key=value; the flags below are shortcuts for the
// common ablations.
#include <charconv>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command_registry.h"
#include "apps/pipeline/track_sequence.h"

namespace sfsat {
namespace {

struct TrackCommandOptions {
  TrackRunOptions run;
  std::string frames;
  std::string overlay_frames;
  bool no_backward = false, no_forward = false, no_color = false, no_silhouette = false;
  bool all_at_once = false, no_remedy = false;
  bool joint_limits = false, velocity_limits = false, ground_contact = false;
  double tau = -1;
  int threads = 0;
};

// A whole string as a non-negative integer ("12"; not "", "1-19", "3x", "-1").
bool ParseFrameIndex(const std::string& text, int* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && *value >= 0;
}

// --frames: FIRST:LAST (inclusive), FIRST: (to the end, *last = -1) or N.
Status ParseFrameRange(const std::string& text, int* first, int* last) {
  const std::string expected = "--frames " + text + ": expected FIRST:LAST, FIRST: or N";
  const size_t colon = text.find(':');
  if (colon == std::string::npos) {
    if (!ParseFrameIndex(text, first)) return Status::Error(expected);
    *last = *first;
    return Status::Ok();
  }
  *first = 0;
  *last = -1;
  if (colon > 0 && !ParseFrameIndex(text.substr(0, colon), first)) return Status::Error(expected);
  if (colon + 1 < text.size() && !ParseFrameIndex(text.substr(colon + 1), last)) {
    return Status::Error(expected);
  }
  if (*last >= 0 && *last < *first) {
    return Status::Error("--frames " + text + ": expected FIRST <= LAST");
  }
  return Status::Ok();
}

Status RunTrackCommand(TrackCommandOptions o) {
  if (!o.frames.empty()) {
    SFSAT_RETURN_IF_ERROR(ParseFrameRange(o.frames, &o.run.first_frame, &o.run.last_frame));
  }
  if (!o.overlay_frames.empty()) {
    std::stringstream ss(o.overlay_frames);
    std::string item;
    while (std::getline(ss, item, ',')) {
      int frame = 0;
      if (!ParseFrameIndex(item, &frame)) {
        return Status::Error("--overlay-frames " + o.overlay_frames + ": expected N,N,...");
      }
      o.run.overlay_frames.push_back(frame);
    }
  }
  nlohmann::json& j = o.run.overrides;
  if (o.no_backward) j["alignment"]["use_backward"] = false;
  if (o.no_forward) j["alignment"]["use_forward"] = false;
  if (o.no_color) j["alignment"]["use_color"] = false;
  if (o.no_silhouette) j["alignment"]["use_silhouette"] = false;
  if (o.tau >= 0) j["alignment"]["tau"] = o.tau;
  if (o.threads > 0) {
    j["alignment"]["num_threads"] = o.threads;
    j["sfs"]["num_threads"] = o.threads;
    j["num_threads"] = o.threads;
  }
  if (o.all_at_once) j["hierarchical"] = false;
  if (o.no_remedy) j["collision_remedy"] = false;
  if (o.joint_limits) j["priors"]["joint_limits"] = true;
  if (o.velocity_limits) j["priors"]["angular_velocity_limits"] = true;
  if (o.ground_contact) j["priors"]["foot_ground_contact"] = true;
  SFSAT_ASSIGN_OR_RETURN(const TrackResult result, RunTrack(o.run));
  int reinitialised = 0, failed = 0;
  std::vector<double> times;
  for (const TrackFrameRecord& f : result.frames) {
    reinitialised += f.status == TrackFrameStatus::kReinitialised;
    failed += f.status == TrackFrameStatus::kFailed;
    times.push_back(f.total_ms);
  }
  std::sort(times.begin(), times.end());
  std::cerr << "track: " << result.frames.size() << " frames, " << reinitialised
            << " re-initialised, " << failed << " failed, median "
            << (times.empty() ? 0.0 : times[times.size() / 2]) << " ms/frame; wrote "
            << o.run.output << "\n";
  return Status::Ok();
}

void SetUp(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<TrackCommandOptions>();
  cmd.add_option("model", o->run.model, "Model directory (e.g. from `sfsat model oracle`)")
      ->required();
  cmd.add_option("sequence", o->run.sequence, "Sequence directory")->required();
  cmd.add_option("-o,--output", o->run.output, "Output directory")->required();
  cmd.add_option("--frames", o->frames, "Frames to track: FIRST:LAST (inclusive), FIRST: or N");
  cmd.add_option("--config", o->run.config_file,
                 "Tracker options (JSON or YAML, docs/tracking.md)");
  cmd.add_option("--set", o->run.settings, "Option key=value, e.g. alignment.tau=0.1 (repeatable)");
  cmd.add_option("--init", o->run.init_file,
                 "Initial state: a state.csv (first row) or one CSV row of DOF values");
  cmd.add_option("--overlay-frames", o->overlay_frames,
                 "Frames to draw overlays for, N,N,... (default: first, middle, last)");
  cmd.add_option("--overlay-camera", o->run.overlay_camera, "Camera name or index for overlays");
  cmd.add_flag("--no-backward", o->no_backward, "Ablation: drop the backward (CSP) term");
  cmd.add_flag("--no-forward", o->no_forward, "Ablation: drop the forward (model point) term");
  cmd.add_flag("--no-color", o->no_color, "Ablation: silhouettes only");
  cmd.add_flag("--no-silhouette", o->no_silhouette, "Ablation: colors only");
  cmd.add_option("--tau", o->tau, "Weight of silhouette vs color residuals");
  cmd.add_flag("--all-at-once", o->all_at_once, "Align all DOFs together (not hierarchical)");
  cmd.add_flag("--no-remedy", o->no_remedy, "Ablation: no collision test / re-initialisation");
  cmd.add_flag("--joint-limits", o->joint_limits, "Penalise joint angles beyond limits");
  cmd.add_flag("--velocity-limits", o->velocity_limits, "Penalise large per-frame rotations");
  cmd.add_flag("--ground-contact", o->ground_contact, "Keep the shins above the ground plane");
  cmd.add_option("--threads", o->threads, "Worker threads (limb stages, Ceres and SFS)");
  cmd.add_flag("-q,--quiet", o->run.quiet, "No progress on stderr");
  *action = [o]() { return RunTrackCommand(*o); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_COMMAND(track, "Track a sequence with an articulated model", sfsat::SetUp);
