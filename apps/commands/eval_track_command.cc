// sfsat eval track DIR SEQUENCE [-o OUT] [--plots]: scores a tracking output
// (docs/track_format.md, written by `sfsat track`) against SEQUENCE/gt/
// (metrics/track/track_evaluation.h): per-joint geodesic errors and their split
// (hinge flexion / off-axis, ball swing / twist), per-DOF errors, torso pivot
// error, MPJPE / PA-MPJPE, lost intervals per limb, the representation floor
// (the model's DOF fitted to the truth, --no-floor skips it), timing. Prints a table on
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
  auto lost_rule =
      std::make_shared<std::string>(LostRotationRuleName(o->evaluation.lost_rotation_rule));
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
                 "... or a joint's rotation error (of --lost-rule) exceeds this")
      ->capture_default_str();
  cmd.add_option("--lost-rule", *lost_rule,
                 "Rotation error of the lost-limb test: representable (hinge flexion, ball "
                 "swing) or geodesic (the whole rotation, twist included)")
      ->check(CLI::IsMember({"representable", "geodesic"}))
      ->capture_default_str();
  auto no_floor = std::make_shared<bool>(false);
  cmd.add_flag("--no-floor", *no_floor,
               "Skip the representation floor (the model's DOF fitted to gt/ per frame)");
  cmd.add_option("--lost-min-frames", o->evaluation.lost_min_frames,
                 "Consecutive over-threshold frames that make a limb lost")
      ->capture_default_str();
  *action = [o, lost_rule, no_floor]() -> Status {
    o->evaluation.representation_floor = !*no_floor;
    SFSAT_ASSIGN_OR_RETURN(o->evaluation.lost_rotation_rule, ParseLostRotationRule(*lost_rule));
    return RunEvalTrack(*o);
  };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_EVAL_SUBCOMMAND(track, "Score a tracked motion (sfsat track output) against gt/",
                               ::sfsat::SetUpEvalTrack);
