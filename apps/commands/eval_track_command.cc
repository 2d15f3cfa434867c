// sfsat eval track DIR SEQUENCE [-o OUT] [--plots]: scores a tracking output
// (docs/track_format.md, written by `sfsat track`) against SEQUENCE/gt/
// (metrics/track/track_evaluation.h): per-joint geodesic and per-DOF errors, torso
// pivot error, MPJPE / PA-MPJPE, lost intervals per limb, timing. Prints a table on
// stdout, writes the metrics JSON (default DIR/eval.json) and with --plots SVG plots
// of estimated vs true angles per DOF (reports/plots/track_plots.h) into DIR/plots/.
// A metric that cannot be computed (not finite) is listed in the JSON's
// "metrics_not_computed" and warned about under the table, and the exit code is 1.
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command_registry.h"
#include "apps/eval_subcommands.h"
#include "apps/pipeline/evaluate_track.h"

namespace sfsat {
namespace {

Status RunEvalTrack(const EvalTrackOptions& o) {
  SFSAT_ASSIGN_OR_RETURN(const TrackEvaluationRun run, RunTrackEvaluation(o));
  std::cout << run.table;
  if (run.metrics_not_computed > 0) {
    return Status::Error(std::to_string(run.metrics_not_computed) +
                         " metric(s) cannot be computed (see the warnings above); the scores of "
                         "this track are not usable");
  }
  return Status::Ok();
}

void SetUpEvalTrack(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<EvalTrackOptions>();
  cmd.add_option("dir", o->track_dir, "Tracking output directory (sfsat track -o DIR)")->required();
  cmd.add_option("sequence", o->sequence, "The tracked sequence (with gt/)")->required();
  cmd.add_option("-o,--output", o->output, "Metrics JSON (default DIR/eval.json)");
  cmd.add_flag("--plots", o->plots, "Write SVG plots of estimated vs true angles per DOF");
  cmd.add_option("--reference-sequence", o->evaluation.reference_sequence,
                 "For a model built from images: the sequence of its reference frame (default: "
                 "the model's provenance.sequence)");
  cmd.add_option("--plots-dir", o->plots_dir, "Where --plots writes (default DIR/plots)");
  cmd.add_option("--lost-position-mm", o->evaluation.lost_position_error_mm,
                 "A limb is over threshold when a joint is farther than this from the truth")
      ->capture_default_str();
  cmd.add_option("--lost-rotation-deg", o->evaluation.lost_rotation_error_deg,
                 "... or a joint's geodesic rotation error exceeds this")
      ->capture_default_str();
  cmd.add_option("--lost-min-frames", o->evaluation.lost_min_frames,
                 "Consecutive over-threshold frames that make a limb lost")
      ->capture_default_str();
  *action = [o]() -> Status { return RunEvalTrack(*o); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_EVAL_SUBCOMMAND(track, "Score a tracked motion (sfsat track output) against gt/",
                               ::sfsat::SetUpEvalTrack);
