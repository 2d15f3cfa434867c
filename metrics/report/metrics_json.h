// Metrics as JSON (nlohmann) and as a fixed-width table for people.
//
// JSON keys carry their unit as a suffix (docs/design.md, Conventions): `_mm`, `_m3`, `_m2`,
// `_s`, `_8bit` (0-255 color units); `_fraction` and `iou` are in [0, 1];
// `num_`/`_voxels` are counts; colors without a suffix are RGB in [0, 1].
// Objects are flat within a section so that reports and regression checks can
// address a value as section.key (e.g. hull.chamfer_mean_mm).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/util/format_fixed.h"
#include "metrics/shape/csp_metrics.h"
#include "metrics/shape/distance_stats.h"
#include "metrics/shape/hull_evaluation.h"
#include "metrics/shape/shape_metrics.h"

namespace sfsat {

// {<prefix>_count, <prefix>_mean_mm, <prefix>_median_mm, <prefix>_p95_mm, <prefix>_max_mm}
// merged into `out`.
void AddDistanceStats(const DistanceStats& stats, const std::string& prefix, nlohmann::json* out);

// chamfer_{mean,median,p95,max}_mm (symmetric), estimate_to_mesh_*, mesh_to_estimate_*,
// chamfer_time_s.
nlohmann::json ChamferToJson(const ChamferResult& chamfer);
// iou, estimate_voxels, reference_voxels, intersection_voxels, union_voxels,
// estimate_volume_m3, reference_volume_m3, reference_covered_fraction,
// estimate_precision, reference_exceeds_grid, reference_unbalanced_columns.
nlohmann::json VoxelIouToJson(const VoxelIouResult& iou);
// inside_fraction, strict_inside_fraction, inside_tolerance_mm, num_inside_test_points,
// num_points_outside_grid.
nlohmann::json InsideFractionToJson(const InsideFractionResult& inside);
// csp_count, csp_distance_{mean,median,p95,max}_mm, csp_within_one_voxel_fraction,
// csp_within_two_voxels_fraction, and when colored: csp_color_mean_abs_error,
// csp_color_mean_abs_error_{r,g,b}, csp_color_mean_signed_error_{r,g,b},
// csp_color_mean_euclidean_error, csp_color_mean_euclidean_error_8bit.
nlohmann::json CspMetricsToJson(const CspMetrics& csp);
// {"hull": {IoU + surface Chamfer + inside fraction}, "csp": {...} (when CSPs),
//  "csp_chamfer": {...} (when CSPs), "reference": {num_mesh_samples, mesh_area_m2},
//  "evaluation_time_s"}.
nlohmann::json HullEvaluationToJson(const HullEvaluation& evaluation);

// A fixed-width table: one row per metric (label, value, unit).
struct MetricRow {
  std::string label;
  std::string value;
  std::string unit;
};
std::string FormatMetricTable(const std::string& title, const std::vector<MetricRow>& rows);
// The short summary of a hull evaluation (IoU, Chamfer, inside fraction, CSPs).
std::vector<MetricRow> HullEvaluationRows(const HullEvaluation& evaluation);

}  // namespace sfsat
