// sfsat track MODEL SEQUENCE -o DIR: articulated tracking with silhouettes and
// color (apps/pipeline/track_sequence.h); writes docs/track_format.md. Every
// tracker option has a key (docs/tracking.md, `--options-table`): give them in
// --config FILE (JSON or YAML) or as --set key=value; the shorthand flags below
// name keys for the common ablations (their help says which).
#include <algorithm>
#include <iostream>
#include <memory>

#include "apps/command_flags.h"
#include "apps/command_registry.h"
#include "apps/pipeline/frame_selection.h"
#include "apps/pipeline/track_sequence.h"

namespace sfsat {
namespace {

struct TrackCommandOptions {
  TrackRunOptions run;
  TrackShorthandFlags flags;
  std::string frames;
  std::string overlay_frames;
};

Status RunTrackCommand(TrackCommandOptions o) {
  if (!o.frames.empty()) {
    SFSAT_RETURN_IF_ERROR(ParseFrameRange(o.frames, &o.run.first_frame, &o.run.last_frame));
  }
  if (!o.overlay_frames.empty()) {
    SFSAT_ASSIGN_OR_RETURN(o.run.overlay_frames, ParseFrameList(o.overlay_frames));
  }
  o.run.options.flags = TrackShorthandKeys(o.flags);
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

void AddShorthandFlags(CLI::App& cmd, TrackShorthandFlags* f) {
  cmd.add_flag("--no-backward", f->no_backward,
               "Ablation: drop the backward (CSP) term (= --set alignment.use_backward=false)");
  cmd.add_flag("--no-forward", f->no_forward,
               "Ablation: drop the forward (model point) term (= --set "
               "alignment.use_forward=false)");
  cmd.add_flag("--no-color", f->no_color,
               "Ablation: silhouettes only (= --set alignment.use_color=false)");
  cmd.add_flag("--no-silhouette", f->no_silhouette,
               "Ablation: colors only (= --set alignment.use_silhouette=false)");
  cmd.add_option("--tau", f->tau,
                 "Weight of silhouette vs color residuals (= --set alignment.tau=X)");
  cmd.add_flag("--all-at-once", f->all_at_once,
               "Align all DOFs together, not hierarchically (= --set hierarchy.enabled=false)");
  cmd.add_flag("--no-remedy", f->no_remedy,
               "Ablation: no collision test / re-initialisation (= --set remedy.enabled=false)");
  cmd.add_flag("--joint-limits", f->joint_limits,
               "Penalise joint angles beyond limits (= --set priors.joint_limits=true)");
  cmd.add_flag("--velocity-limits", f->velocity_limits,
               "Penalise large per-frame rotations (= --set priors.angular_velocity_limits=true)");
  cmd.add_flag("--ground-contact", f->ground_contact,
               "Keep the shins above the ground plane (= --set priors.foot_ground_contact=true)");
  cmd.add_option("--threads", f->threads,
                 "Worker threads (= --set parallelism.num_threads=N, alignment.num_threads=N and "
                 "sfs.<stage>.num_threads=N)")
      ->check(CLI::Range(1, kMaxThreadsFlag));
}

void SetUp(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<TrackCommandOptions>();
  cmd.add_option("model", o->run.model, "Model directory (e.g. from `sfsat model oracle`)")
      ->required();
  cmd.add_option("sequence", o->run.sequence, "Sequence directory")->required();
  cmd.add_option("-o,--output", o->run.output, "Output directory")->required();
  cmd.add_option("--frames", o->frames, "Frames to track: FIRST:LAST (inclusive), FIRST: or N");
  AddOptionSourceFlags(cmd, &o->run.options, "alignment.tau=0.1");
  AddOptionsTableFlag(cmd, TrackOptionsTable);
  cmd.add_option("--init", o->run.init_file,
                 "Initial state: a state.csv (first row), one CSV row of DOF values (= "
                 "initialisation.state), or 'oracle': the sequence's true state (an ablation, "
                 "labelled initialisation.state_source = oracle in the outputs)");
  cmd.add_option("--overlay-frames", o->overlay_frames,
                 "Frames to draw overlays for, N,N,... (default: first, middle, last)");
  cmd.add_option("--overlay-camera", o->run.overlay_camera, "Camera name or index for overlays");
  AddShorthandFlags(cmd, &o->flags);
  cmd.add_flag("-q,--quiet", o->run.quiet, "No progress on stderr");
  AddForceFlag(cmd, &o->run.force);
  *action = [o]() { return RunTrackCommand(*o); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_COMMAND(track, "Track a sequence with an articulated model", sfsat::SetUp);
