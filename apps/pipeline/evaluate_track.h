// `sfsat eval track` as a library call, shared by the eval command and the demo:
// score a tracking output (docs/track_format.md) against SEQUENCE/gt/, write the
// metrics JSON and optionally SVG plots, and return the metrics and the table.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/util/status.h"
#include "metrics/track/track_evaluation.h"

namespace sfsat {

struct EvalTrackOptions {
  std::string track_dir;
  std::string sequence;
  std::string output;  // default <track_dir>/eval.json
  bool plots = false;
  std::string plots_dir;  // default <track_dir>/plots
  TrackEvaluationOptions evaluation;
};

struct TrackEvaluationRun {
  nlohmann::json metrics;
  std::string table;  // what `sfsat eval track` prints, warnings last
  // Metrics that cannot be computed (not finite): listed by dotted path in
  // metrics["metrics_not_computed"] and as warnings at the end of the table.
  size_t metrics_not_computed = 0;
};

StatusOr<TrackEvaluationRun> RunTrackEvaluation(const EvalTrackOptions& options);

}  // namespace sfsat
