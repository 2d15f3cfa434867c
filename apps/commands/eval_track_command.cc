// sfsat eval track DIR SEQUENCE [-o OUT] [--plots]: scores a tracking output
// (docs/track_format.md, written by `sfsat track`) against SEQUENCE/gt/
// (metrics/track/track_evaluation.h): per-joint geodesic and per-DOF errors, torso
// pivot error, MPJPE / PA-MPJPE, lost intervals per limb, timing. Prints a table on
// stdout, writes the metrics JSON (default DIR/eval.json) and with --plots SVG plots
// of estimated vs true angles per DOF (reports/plots/track_plots.h) into DIR/plots/.
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command_registry.h"
#include "apps/eval_subcommands.h"
#include "core/io/text_file.h"
#include "metrics/report/track_metrics_json.h"
#include "metrics/track/track_evaluation.h"
#include "reports/plots/track_plots.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

struct EvalTrackOptions {
  std::string track_dir;
  std::string sequence;
  std::string output;  // default <track_dir>/eval.json
  bool plots = false;
  std::string plots_dir;  // default <track_dir>/plots
  TrackEvaluationOptions evaluation;
};

Status RunEvalTrack(const EvalTrackOptions& o) {
  SFSAT_ASSIGN_OR_RETURN(const TrackEvaluation evaluation,
                         EvaluateTrackDirectory(o.track_dir, o.sequence, o.evaluation));
  nlohmann::json metrics = TrackEvaluationToJson(evaluation);
  metrics["track_dir"] = o.track_dir;
  metrics["sequence"] = o.sequence;
  const std::string output =
      o.output.empty() ? (fs::path(o.track_dir) / "eval.json").string() : o.output;
  const fs::path parent = fs::path(output).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) return Status::Error(parent.string() + ": cannot create directory: " + ec.message());
  }
  SFSAT_RETURN_IF_ERROR(WriteTextFile(output, metrics.dump(2) + "\n"));
  std::cout << FormatMetricTable(o.track_dir + "  vs  " + o.sequence + "/gt",
                                 TrackEvaluationRows(evaluation));
  std::cerr << "eval track: wrote " << output << "\n";
  if (o.plots) {
    const std::string plots_dir =
        o.plots_dir.empty() ? (fs::path(o.track_dir) / "plots").string() : o.plots_dir;
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> files,
                           WriteTrackPlots(evaluation, plots_dir));
    std::cerr << "eval track: wrote " << files.size() << " plots into " << plots_dir << "\n";
  }
  return Status::Ok();
}

void SetUpEvalTrack(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<EvalTrackOptions>();
  cmd.add_option("dir", o->track_dir, "Tracking output directory (sfsat track -o DIR)")->required();
  cmd.add_option("sequence", o->sequence, "The tracked sequence (with gt/)")->required();
  cmd.add_option("-o,--output", o->output, "Metrics JSON (default DIR/eval.json)");
  cmd.add_flag("--plots", o->plots, "Write SVG plots of estimated vs true angles per DOF");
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
