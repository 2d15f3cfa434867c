#include "apps/pipeline/evaluate_track.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"
#include "metrics/report/track_metrics_json.h"
#include "reports/plots/track_plots.h"

namespace sfsat {

namespace fs = std::filesystem;

namespace {

// A metric, or a per-frame series, that holds values that cannot be computed.
struct NotComputed {
  std::string path;  // dotted, in the metrics JSON
  size_t count = 1;  // values not computed
  size_t total = 1;  // values of the metric (1, or a series' length)
};

// The metrics in j that hold a number that is not finite (JSON writes it as
// null): statistics that cannot be computed from the inputs, e.g. of states so
// absurd that every error overflows; and per-frame series of numbers with such
// values (a series' statistics leave them out, so they may look finite).
void CollectNonFiniteMetrics(const nlohmann::json& j, const std::string& path,
                             std::vector<NotComputed>* out) {
  const auto not_finite = [](const nlohmann::json& v) {
    return v.is_null() || (v.is_number_float() && !std::isfinite(v.get<double>()));
  };
  if (j.is_object()) {
    for (const auto& item : j.items()) {
      CollectNonFiniteMetrics(item.value(), path.empty() ? item.key() : path + "." + item.key(),
                              out);
    }
  } else if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    out->push_back({path});
  } else if (j.is_array() && !j.empty() && std::all_of(j.begin(), j.end(), [&](const auto& v) {
               return v.is_number() || v.is_null();
             })) {
    const auto count = static_cast<size_t>(std::count_if(j.begin(), j.end(), not_finite));
    if (count > 0) out->push_back({path, count, j.size()});
  }
}

// Warning lines for the table: every metric that cannot be computed, by path.
std::string NotComputedWarnings(const std::vector<NotComputed>& metrics, const std::string& file) {
  std::string text;
  for (const NotComputed& m : metrics) {
    text += "warning: " + m.path + " cannot be computed (";
    if (m.total > 1 || m.count > 1) {
      text += std::to_string(m.count) + " of " + std::to_string(m.total) + " values";
    } else {
      text += "not a finite number";
    }
    text += "; null in " + file + ")\n";
  }
  return text;
}

}  // namespace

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
  std::vector<NotComputed> not_computed;
  CollectNonFiniteMetrics(metrics, "", &not_computed);
  metrics["metrics_not_computed"] = nlohmann::json::array();
  for (const NotComputed& m : not_computed) metrics["metrics_not_computed"].push_back(m.path);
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
                                   TrackEvaluationRows(evaluation)) +
                 NotComputedWarnings(not_computed, output);
  result.metrics_not_computed = not_computed.size();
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
