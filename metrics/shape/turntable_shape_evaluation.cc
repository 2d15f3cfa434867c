#include "metrics/shape/turntable_shape_evaluation.h"

#include <algorithm>
#include <chrono>
#include <sstream>

#include "metrics/report/metrics_json.h"

namespace sfsat {
namespace {

StatusOr<ScoredHull> ScoreHull(const TriangleMesh& mesh, const MeshSurfaceDistance& surface,
                               const ScoredHullInput& input, const HullEvaluationOptions& options,
                               const std::string& what) {
  ScoredHull scored;
  HullEvaluationInput hull;
  hull.hull = input.hull;
  hull.surface_points_m = input.surface_points_m;
  StatusOr<HullEvaluation> evaluation = EvaluateHull(mesh, hull, options);
  if (!evaluation.ok()) return evaluation.status().WithContext(what);
  scored.shape = std::move(*evaluation);
  if (!input.surface_colors_rgb.empty()) {
    CspMetricsOptions color_options;
    color_options.voxel_size_m = input.hull.geometry.voxel_size_m;
    StatusOr<CspMetrics> colors = ComputeCspMetrics(
        input.surface_points_m, input.surface_colors_rgb, mesh, surface, color_options);
    if (!colors.ok()) return colors.status().WithContext(what + " colors");
    scored.colors = *colors;
    scored.has_colors = scored.colors.has_color;
  }
  return scored;
}

nlohmann::json MotionJson(const MotionErrors& e) {
  nlohmann::json frames = nlohmann::json::array();
  for (const FrameMotionError& f : e.frames) {
    frames.push_back({{"frame", f.frame},
                      {"rotation_error_deg", f.rotation_error_deg},
                      {"translation_error_mm", f.translation_error_mm}});
  }
  return {{"num_frames", e.frames.size()},
          {"rotation_rms_deg", e.rotation_rms_deg},
          {"rotation_max_deg", e.rotation_max_deg},
          {"translation_rms_mm", e.translation_rms_mm},
          {"translation_max_mm", e.translation_max_mm},
          {"frames", frames}};
}

nlohmann::json HullJson(const ScoredHull& h) {
  nlohmann::json j = VoxelIouToJson(h.shape.iou);
  j.update(ChamferToJson(h.shape.surface_chamfer));
  j.update(InsideFractionToJson(h.shape.inside));
  j["num_surface_points"] = h.shape.surface_chamfer.estimate_to_mesh.count;
  if (h.has_colors) {
    j["color_mean_abs_error"] = h.colors.color_mean_abs_error;
    j["color_mean_euclidean_error"] = h.colors.color_mean_euclidean_error;
    j["color_mean_euclidean_error_8bit"] = h.colors.color_mean_euclidean_error_8bit;
    j["color_mean_signed_error_rgb"] = {h.colors.color_mean_signed_error_rgb.x(),
                                        h.colors.color_mean_signed_error_rgb.y(),
                                        h.colors.color_mean_signed_error_rgb.z()};
  }
  return j;
}

// A table with one value column per hull.
std::string ComparisonTable(
    const std::vector<std::string>& columns,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& rows,
    const std::vector<std::string>& units) {
  size_t label_width = 6;
  std::vector<size_t> widths;
  for (const std::string& c : columns) widths.push_back(c.size());
  for (const auto& [label, values] : rows) {
    label_width = std::max(label_width, label.size());
    for (size_t i = 0; i < values.size(); ++i) widths[i] = std::max(widths[i], values[i].size());
  }
  const auto pad_right = [](const std::string& s, size_t w) {
    return s + std::string(w > s.size() ? w - s.size() : 0, ' ');
  };
  const auto pad_left = [](const std::string& s, size_t w) {
    return std::string(w > s.size() ? w - s.size() : 0, ' ') + s;
  };
  size_t total = label_width + 6;
  for (size_t w : widths) total += w + 2;
  const std::string rule(total, '-');
  std::ostringstream out;
  out << rule << "\n" << pad_right("hull", label_width);
  for (size_t i = 0; i < columns.size(); ++i) out << "  " << pad_left(columns[i], widths[i]);
  out << "  unit\n" << rule << "\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    out << pad_right(rows[r].first, label_width);
    for (size_t i = 0; i < rows[r].second.size(); ++i) {
      out << "  " << pad_left(rows[r].second[i], widths[i]);
    }
    out << "  " << units[r] << "\n";
  }
  out << rule << "\n";
  return out.str();
}

}  // namespace

StatusOr<TurntableShapeEvaluation> EvaluateTurntableShape(
    const TurntableShapeEvaluationInput& input, const HullEvaluationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (input.shape == nullptr || input.reference_mesh == nullptr) {
    return Status::Error("EvaluateTurntableShape: missing shape or reference mesh");
  }
  const ShapeDirectory& shape = *input.shape;
  const TriangleMesh& mesh = *input.reference_mesh;
  SFSAT_RETURN_IF_ERROR(mesh.Check().WithContext("reference mesh"));
  TurntableShapeEvaluation e;
  for (const Eigen::Vector3d& p : mesh.positions_m) e.centre_m += p;
  e.centre_m /= static_cast<double>(mesh.positions_m.size());
  std::vector<int> frames;
  std::vector<Rigid3d> final_motions, direct_motions;
  for (const ShapeMotionRow& row : shape.motions) {
    frames.push_back(row.frame);
    final_motions.push_back(row.frame_from_reference);
    direct_motions.push_back(row.direct_frame_from_reference);
  }
  SFSAT_ASSIGN_OR_RETURN(
      e.motion, ComputeMotionErrors(frames, final_motions, input.true_motions, e.centre_m));
  SFSAT_ASSIGN_OR_RETURN(
      e.direct_motion, ComputeMotionErrors(frames, direct_motions, input.true_motions, e.centre_m));
  SFSAT_ASSIGN_OR_RETURN(const MeshSurfaceDistance surface, MeshSurfaceDistance::Build(mesh));
  ScoredHullInput refined;
  refined.hull = shape.hull.View();
  refined.surface_points_m = shape.surface_points_m;
  refined.surface_colors_rgb = shape.surface_colors_rgb;
  SFSAT_ASSIGN_OR_RETURN(e.refined, ScoreHull(mesh, surface, refined, options, "refined hull"));
  if (shape.tolerant_hull) {
    // Its surface: the occupied voxels with an empty (or out-of-grid) 6-neighbour.
    ScoredHullInput tolerant;
    tolerant.hull = shape.tolerant_hull->View();
    const VoxelGridGeometry& g = tolerant.hull.geometry;
    const auto occupied = [&](int x, int y, int z) {
      return x >= 0 && y >= 0 && z >= 0 && x < g.dims.x() && y < g.dims.y() && z < g.dims.z() &&
             tolerant.hull.Occupied(x, y, z);
    };
    for (int z = 0; z < g.dims.z(); ++z) {
      for (int y = 0; y < g.dims.y(); ++y) {
        for (int x = 0; x < g.dims.x(); ++x) {
          if (!occupied(x, y, z)) continue;
          if (!occupied(x - 1, y, z) || !occupied(x + 1, y, z) || !occupied(x, y - 1, z) ||
              !occupied(x, y + 1, z) || !occupied(x, y, z - 1) || !occupied(x, y, z + 1)) {
            tolerant.surface_points_m.push_back(g.Centre(x, y, z));
          }
        }
      }
    }
    SFSAT_ASSIGN_OR_RETURN(e.tolerant,
                           ScoreHull(mesh, surface, tolerant, options, "tolerant hull"));
  }
  SFSAT_ASSIGN_OR_RETURN(
      e.single_frame, ScoreHull(mesh, surface, input.single_frame, options, "single-frame hull"));
  e.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

nlohmann::json TurntableShapeEvaluationToJson(const TurntableShapeEvaluation& e,
                                              const ShapeDirectory& shape) {
  nlohmann::json j = {{"motion", MotionJson(e.motion)},
                      {"direct_motion", MotionJson(e.direct_motion)},
                      {"translation_centre_m", {e.centre_m.x(), e.centre_m.y(), e.centre_m.z()}},
                      {"refined", HullJson(e.refined)},
                      {"single_frame", HullJson(e.single_frame)},
                      {"evaluation_time_s", e.time_s}};
  if (e.tolerant) j["tolerant"] = HullJson(*e.tolerant);
  j["loop_closure"] = shape.summary.value("loop_closure", nlohmann::json::object());
  j["warnings"] = shape.summary.value("warnings", nlohmann::json::array());
  return j;
}

std::string TurntableShapeEvaluationTable(const TurntableShapeEvaluation& e,
                                          const ShapeDirectory& shape, const std::string& title) {
  std::vector<MetricRow> motion = {{"frames", std::to_string(e.motion.frames.size()), ""}};
  for (const auto& [prefix, errors] : {std::pair<std::string, const MotionErrors*>{"", &e.motion},
                                       {"direct: ", &e.direct_motion}}) {
    motion.push_back({prefix + "rotation RMS / max",
                      FormatFixed(errors->rotation_rms_deg, 3) + " / " +
                          FormatFixed(errors->rotation_max_deg, 3),
                      "deg"});
    motion.push_back({prefix + "translation RMS / max",
                      FormatFixed(errors->translation_rms_mm, 2) + " / " +
                          FormatFixed(errors->translation_max_mm, 2),
                      "mm"});
  }
  const nlohmann::json loop = shape.summary.value("loop_closure", nlohmann::json::object());
  if (loop.value("applied", false)) {
    const auto pair = [&](const char* rotation, const char* translation) {
      return FormatFixed(loop.value(rotation, 0.0), 3) + " / " +
             FormatFixed(loop.value(translation, 0.0), 2);
    };
    motion.push_back({"loop closure error before",
                      pair("loop_rotation_deg_before", "loop_translation_mm_before"), "deg / mm"});
    motion.push_back({"edge errors after: max",
                      pair("max_edge_rotation_deg_after", "max_edge_translation_mm_after"),
                      "deg / mm"});
    motion.push_back({"edge errors RMS before",
                      pair("rms_edge_rotation_deg_before", "rms_edge_translation_mm_before"),
                      "deg / mm"});
    motion.push_back({"edge errors RMS after",
                      pair("rms_edge_rotation_deg_after", "rms_edge_translation_mm_after"),
                      "deg / mm"});
  }
  std::vector<const ScoredHull*> hulls = {&e.refined};
  std::vector<std::string> columns = {"refined"};
  if (e.tolerant) {
    hulls.push_back(&*e.tolerant);
    columns.push_back("tolerant");
  }
  hulls.push_back(&e.single_frame);
  columns.push_back("single frame");
  std::vector<std::pair<std::string, std::vector<std::string>>> rows;
  std::vector<std::string> units;
  const auto add = [&](const std::string& label, const std::string& unit, auto value) {
    std::vector<std::string> values;
    for (const ScoredHull* h : hulls) values.push_back(value(*h));
    rows.emplace_back(label, values);
    units.push_back(unit);
  };
  add("voxels", "",
      [](const ScoredHull& h) { return std::to_string(h.shape.iou.estimate_voxels); });
  add("IoU", "", [](const ScoredHull& h) { return FormatFixed(h.shape.iou.iou, 4); });
  add("Chamfer mean", "mm", [](const ScoredHull& h) {
    return FormatFixed(h.shape.surface_chamfer.symmetric.mean_mm, 2);
  });
  add("Chamfer median", "mm", [](const ScoredHull& h) {
    return FormatFixed(h.shape.surface_chamfer.symmetric.median_mm, 2);
  });
  add("Chamfer p95", "mm",
      [](const ScoredHull& h) { return FormatFixed(h.shape.surface_chamfer.symmetric.p95_mm, 2); });
  add("hull -> mesh mean", "mm", [](const ScoredHull& h) {
    return FormatFixed(h.shape.surface_chamfer.estimate_to_mesh.mean_mm, 2);
  });
  add("mesh -> hull mean", "mm", [](const ScoredHull& h) {
    return FormatFixed(h.shape.surface_chamfer.mesh_to_estimate.mean_mm, 2);
  });
  add("mesh inside (strict)", "fraction",
      [](const ScoredHull& h) { return FormatFixed(h.shape.inside.strict_inside_fraction, 4); });
  add("mesh inside (half voxel)", "fraction",
      [](const ScoredHull& h) { return FormatFixed(h.shape.inside.inside_fraction, 4); });
  add("color error (Euclid.)", "8-bit RGB", [](const ScoredHull& h) {
    return h.has_colors ? FormatFixed(h.colors.color_mean_euclidean_error_8bit, 1)
                        : std::string("-");
  });
  std::string table = FormatMetricTable(title, motion);
  table += ComparisonTable(columns, rows, units);
  for (const auto& w : shape.summary.value("warnings", nlohmann::json::array())) {
    table += "warning: " + w.get<std::string>() + "\n";
  }
  return table;
}

}  // namespace sfsat
