#include "apps/pipeline/track_sequence.h"

#include <filesystem>
#include <iostream>

#include "apps/pipeline/hull_run_options.h"
#include "apps/pipeline/initial_state.h"
#include "apps/pipeline/track_outputs.h"
#include "core/io/option_fields.h"
#include "core/io/output_folder.h"
#include "core/model/articulated_model_io.h"
#include "core/sequence/sequence.h"
#include "metrics/track/true_state.h"
#include "tracker/track/sequence_tracker.h"

namespace sfsat {
namespace fs = std::filesystem;
using json = nlohmann::json;

json TrackShorthandKeys(const TrackShorthandFlags& f) {
  json j = json::object();
  if (f.no_backward) j["alignment"]["use_backward"] = false;
  if (f.no_forward) j["alignment"]["use_forward"] = false;
  if (f.no_color) j["alignment"]["use_color"] = false;
  if (f.no_silhouette) j["alignment"]["use_silhouette"] = false;
  if (f.tau >= 0) j["alignment"]["tau"] = f.tau;
  if (f.threads > 0) {
    j["parallelism"]["num_threads"] = f.threads;
    j["alignment"]["num_threads"] = f.threads;
    SetSfsThreadKeys(f.threads, &j["sfs"]);
  }
  if (f.all_at_once) j["hierarchy"]["enabled"] = false;
  if (f.no_remedy) j["remedy"]["enabled"] = false;
  if (f.joint_limits) j["priors"]["joint_limits"] = true;
  if (f.velocity_limits) j["priors"]["angular_velocity_limits"] = true;
  if (f.ground_contact) j["priors"]["foot_ground_contact"] = true;
  return j;
}

StatusOr<TrackerOptions> TrackerOptionsOfRun(const TrackRunOptions& o) {
  TrackerOptions options;
  SFSAT_RETURN_IF_ERROR(ApplyOptionSources(o.options, &options).WithContext("tracker options"));
  if (!o.init_file.empty() && o.init_file != kOracleInit) {
    SFSAT_ASSIGN_OR_RETURN(options.initialisation.state, ReadInitialState(o.init_file));
    options.initialisation.state_source = "file";
  }
  return options;
}

std::string TrackOptionsTable() { return OptionsTableMarkdown(OptionRows(TrackerOptions())); }

StatusOr<TrackResult> RunTrack(const TrackRunOptions& o) {
  SFSAT_ASSIGN_OR_RETURN(TrackerOptions options, TrackerOptionsOfRun(o));
  SFSAT_ASSIGN_OR_RETURN(const ArticulatedModel model, ReadArticulatedModel(o.model));
  SFSAT_ASSIGN_OR_RETURN(const SequenceReader sequence, SequenceReader::Open(o.sequence));
  if (o.init_file == kOracleInit) {
    // The harness computes the true first state from gt/; the tracker only sees a state.
    StatusOr<std::vector<std::vector<double>>> truth =
        TrueModelStates(model, o.sequence, {o.first_frame}, "");
    if (!truth.ok()) return truth.status().WithContext("--init oracle");
    options.initialisation.state = truth->front();
    options.initialisation.state_source = "oracle";
    if (!o.quiet) {
      std::cerr << "track: starting from the true state of frame " << o.first_frame
                << " (--init oracle, an ablation)\n";
    }
  }
  const int last = o.last_frame < 0 ? sequence.info().num_frames - 1 : o.last_frame;
  for (const int frame : o.overlay_frames) {
    if (frame < o.first_frame || frame > last) {
      return Status::Error("--overlay-frames: frame " + std::to_string(frame) +
                           " is not tracked (the frames tracked are " +
                           std::to_string(o.first_frame) + "-" + std::to_string(last) + ")");
    }
  }
  SFSAT_ASSIGN_OR_RETURN(const int overlay_camera,
                         FindOverlayCamera(sequence.calibration(), o.overlay_camera));
  if (!o.quiet) {
    std::cerr << "track: model " << o.model << " (" << model.points.size() << " points, "
              << model.NumDof() << " DOF), sequence " << o.sequence << " frames " << o.first_frame
              << "-" << last << ", " << sequence.calibration().size() << " cameras\n";
  }
  SFSAT_ASSIGN_OR_RETURN(const SequenceTracker tracker, SequenceTracker::Create(model, options));
  // The whole output is written into a staging folder and replaces o.output
  // only when complete (core/io/output_folder.h).
  SFSAT_ASSIGN_OR_RETURN(
      OutputFolder folder,
      OutputFolder::Prepare(
          o.output, {.kind = "track",
                     .inputs = {o.model, o.sequence, o.init_file == kOracleInit ? "" : o.init_file,
                                o.options.config_file},
                     .force = o.force}));
  if (!o.quiet) {
    std::cerr << "track: " << tracker.model().points.size() << " model points after thinning to "
              << options.model.point_spacing_m * 1e3 << " mm\n";
  }
  TrackProgress progress = nullptr;
  if (!o.quiet) {
    progress = [](int done, int total) {
      std::cerr << "\rtrack: frame " << done << "/" << total << std::flush;
      if (done == total) std::cerr << "\n";
    };
  }
  SFSAT_ASSIGN_OR_RETURN(TrackResult result,
                         tracker.Track(sequence, o.first_frame, last, progress));
  result.model_dir = o.model;
  result.sequence_dir = o.sequence;

  const std::string& dir = folder.path();
  SFSAT_RETURN_IF_ERROR(WriteTrackBvh((fs::path(dir) / "motion.bvh").string(), tracker.model(),
                                      result, sequence.info().fps));
  std::vector<int> overlay_frames = o.overlay_frames;
  if (overlay_frames.empty()) overlay_frames = {o.first_frame, (o.first_frame + last) / 2, last};
  SFSAT_RETURN_IF_ERROR(
      WriteTrackOverlays(dir, sequence, overlay_camera, tracker.model(), result, overlay_frames));
  // The TrackResult files last: track.json with "complete" is the final write.
  SFSAT_RETURN_IF_ERROR(WriteTrackResult(dir, result));
  SFSAT_RETURN_IF_ERROR(folder.Commit());
  return result;
}

}  // namespace sfsat
