#include "metrics/report/metrics_json.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace sfsat {

void AddDistanceStats(const DistanceStats& stats, const std::string& prefix, nlohmann::json* out) {
  (*out)[prefix + "_count"] = stats.count;
  (*out)[prefix + "_mean_mm"] = stats.mean_mm;
  (*out)[prefix + "_median_mm"] = stats.median_mm;
  (*out)[prefix + "_p95_mm"] = stats.p95_mm;
  (*out)[prefix + "_max_mm"] = stats.max_mm;
}

nlohmann::json ChamferToJson(const ChamferResult& chamfer) {
  nlohmann::json j = nlohmann::json::object();
  j["chamfer_mean_mm"] = chamfer.symmetric.mean_mm;
  j["chamfer_median_mm"] = chamfer.symmetric.median_mm;
  j["chamfer_p95_mm"] = chamfer.symmetric.p95_mm;
  j["chamfer_max_mm"] = chamfer.symmetric.max_mm;
  AddDistanceStats(chamfer.estimate_to_mesh, "estimate_to_mesh", &j);
  AddDistanceStats(chamfer.mesh_to_estimate, "mesh_to_estimate", &j);
  j["chamfer_time_s"] = chamfer.time_s;
  return j;
}

nlohmann::json VoxelIouToJson(const VoxelIouResult& iou) {
  return {{"iou", iou.iou},
          {"estimate_voxels", iou.estimate_voxels},
          {"reference_voxels", iou.reference_voxels},
          {"intersection_voxels", iou.intersection_voxels},
          {"union_voxels", iou.union_voxels},
          {"estimate_volume_m3", iou.estimate_volume_m3},
          {"reference_volume_m3", iou.reference_volume_m3},
          {"reference_covered_fraction", iou.reference_covered_fraction},
          {"estimate_precision", iou.estimate_precision},
          {"reference_exceeds_grid", iou.reference_exceeds_grid},
          {"reference_unbalanced_columns", iou.reference_unbalanced_columns}};
}

nlohmann::json InsideFractionToJson(const InsideFractionResult& inside) {
  return {{"inside_fraction", inside.inside_fraction},
          {"strict_inside_fraction", inside.strict_inside_fraction},
          {"inside_tolerance_mm", 1000.0 * inside.tolerance_m},
          {"num_inside_test_points", inside.num_points},
          {"num_points_outside_grid", inside.num_outside_grid}};
}

nlohmann::json CspMetricsToJson(const CspMetrics& csp) {
  nlohmann::json j = nlohmann::json::object();
  j["csp_count"] = csp.num_csps;
  j["csp_distance_mean_mm"] = csp.distance.mean_mm;
  j["csp_distance_median_mm"] = csp.distance.median_mm;
  j["csp_distance_p95_mm"] = csp.distance.p95_mm;
  j["csp_distance_max_mm"] = csp.distance.max_mm;
  j["csp_within_one_voxel_fraction"] = csp.within_one_voxel_fraction;
  j["csp_within_two_voxels_fraction"] = csp.within_two_voxels_fraction;
  j["csp_has_color"] = csp.has_color;
  if (csp.has_color) {
    const char* channels[3] = {"r", "g", "b"};
    j["csp_color_mean_abs_error"] = csp.color_mean_abs_error;
    for (int c = 0; c < 3; ++c) {
      j[std::string("csp_color_mean_abs_error_") + channels[c]] = csp.color_mean_abs_error_rgb[c];
      j[std::string("csp_color_mean_signed_error_") + channels[c]] =
          csp.color_mean_signed_error_rgb[c];
    }
    j["csp_color_mean_euclidean_error"] = csp.color_mean_euclidean_error;
    j["csp_color_mean_euclidean_error_8bit"] = csp.color_mean_euclidean_error_8bit;
  }
  return j;
}

nlohmann::json HullEvaluationToJson(const HullEvaluation& evaluation) {
  nlohmann::json hull = VoxelIouToJson(evaluation.iou);
  hull.update(ChamferToJson(evaluation.surface_chamfer));
  hull.update(InsideFractionToJson(evaluation.inside));
  nlohmann::json j = {{"hull", hull},
                      {"reference",
                       {{"num_mesh_samples", evaluation.num_mesh_samples},
                        {"mesh_area_m2", evaluation.mesh_area_m2}}},
                      {"evaluation_time_s", evaluation.time_s}};
  if (evaluation.has_csps) {
    j["csp"] = CspMetricsToJson(evaluation.csp);
    j["csp_chamfer"] = ChamferToJson(evaluation.csp_chamfer);
  }
  return j;
}

std::string FormatMetricTable(const std::string& title, const std::vector<MetricRow>& rows) {
  size_t label_width = 6, value_width = 5;
  for (const MetricRow& row : rows) {
    label_width = std::max(label_width, row.label.size());
    value_width = std::max(value_width, row.value.size());
  }
  std::ostringstream out;
  const auto pad_right = [](const std::string& s, size_t w) {
    return s + std::string(w > s.size() ? w - s.size() : 0, ' ');
  };
  const auto pad_left = [](const std::string& s, size_t w) {
    return std::string(w > s.size() ? w - s.size() : 0, ' ') + s;
  };
  const std::string rule(label_width + value_width + 8, '-');
  out << title << "\n" << rule << "\n";
  out << pad_right("metric", label_width) << "  " << pad_left("value", value_width) << "  unit\n";
  out << rule << "\n";
  for (const MetricRow& row : rows) {
    out << pad_right(row.label, label_width) << "  " << pad_left(row.value, value_width) << "  "
        << row.unit << "\n";
  }
  out << rule << "\n";
  return out.str();
}

std::vector<MetricRow> HullEvaluationRows(const HullEvaluation& e) {
  const auto count = [](int64_t n) { return std::to_string(n); };
  std::vector<MetricRow> rows = {
      {"hull voxels", count(e.iou.estimate_voxels), ""},
      {"hull IoU", FormatFixed(e.iou.iou, 4), ""},
      {"hull Chamfer mean", FormatFixed(e.surface_chamfer.symmetric.mean_mm, 2), "mm"},
      {"hull Chamfer median", FormatFixed(e.surface_chamfer.symmetric.median_mm, 2), "mm"},
      {"hull Chamfer p95", FormatFixed(e.surface_chamfer.symmetric.p95_mm, 2), "mm"},
      {"hull -> mesh mean", FormatFixed(e.surface_chamfer.estimate_to_mesh.mean_mm, 2), "mm"},
      {"mesh -> hull mean", FormatFixed(e.surface_chamfer.mesh_to_estimate.mean_mm, 2), "mm"},
      {"mesh inside hull", FormatFixed(e.inside.inside_fraction, 4),
       "fraction (tol " + FormatFixed(1000.0 * e.inside.tolerance_m, 1) + " mm)"},
      {"mesh inside hull (strict)", FormatFixed(e.inside.strict_inside_fraction, 4), "fraction"},
  };
  if (e.has_csps) {
    rows.push_back({"CSPs", count(e.csp.num_csps), ""});
    rows.push_back({"CSP distance mean", FormatFixed(e.csp.distance.mean_mm, 2), "mm"});
    rows.push_back({"CSP distance median", FormatFixed(e.csp.distance.median_mm, 2), "mm"});
    rows.push_back({"CSP distance p95", FormatFixed(e.csp.distance.p95_mm, 2), "mm"});
    rows.push_back(
        {"CSPs within 1 voxel", FormatFixed(e.csp.within_one_voxel_fraction, 4), "fraction"});
    if (e.csp.has_color) {
      rows.push_back({"CSP color error (Euclid.)",
                      FormatFixed(e.csp.color_mean_euclidean_error_8bit, 1), "8-bit RGB"});
    }
    rows.push_back(
        {"mesh -> CSP mean", FormatFixed(e.csp_chamfer.mesh_to_estimate.mean_mm, 2), "mm"});
  }
  return rows;
}

}  // namespace sfsat
