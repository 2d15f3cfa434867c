#include "apps/pipeline/evaluate_track.h"

#include <filesystem>
#include <iostream>

#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"
#include "metrics/report/track_metrics_json.h"
#include "reports/plots/track_plots.h"

namespace sfsat {

namespace fs = std::filesystem;

StatusOr<TrackEvaluationRun> RunTrackEvaluation(const EvalTrackOptions& o) {
  const std::string output =
      o.output.empty() ? (fs::path(o.track_dir) / "eval.json").string() : o.output;
  // The metrics and plots annotate the track folder by default; the sequence is
  // never written into.
  SFSAT_RETURN_IF_ERROR(CheckOutsideInputs(output, {o.sequence}));
  if (o.plots && !o.plots_dir.empty()) {
    SFSAT_RETURN_IF_ERROR(CheckOutsideInputs(o.plots_dir, {o.sequence}));
  }
  SFSAT_ASSIGN_OR_RETURN(const TrackEvaluation evaluation,
                         EvaluateTrackDirectory(o.track_dir, o.sequence, o.evaluation));
  nlohmann::json metrics = TrackEvaluationToJson(evaluation);
  metrics["track_dir"] = o.track_dir;
  metrics["sequence"] = o.sequence;
  const fs::path parent = fs::path(output).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) return Status::Error(parent.string() + ": cannot create directory: " + ec.message());
  }
  SFSAT_RETURN_IF_ERROR(WriteTextFile(output, JsonText(metrics) + "\n"));
  TrackEvaluationRun result;
  result.table = FormatMetricTable(o.track_dir + "  vs  " + o.sequence + "/gt",
                                   TrackEvaluationRows(evaluation));
  std::cerr << "eval track: wrote " << output << "\n";
  if (o.plots) {
    const std::string plots_dir =
        o.plots_dir.empty() ? (fs::path(o.track_dir) / "plots").string() : o.plots_dir;
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> files,
                           WriteTrackPlots(evaluation, plots_dir));
    std::cerr << "eval track: wrote " << files.size() << " plots into " << plots_dir << "\n";
  }
  result.metrics = std::move(metrics);
  return result;
}

}  // namespace sfsat
