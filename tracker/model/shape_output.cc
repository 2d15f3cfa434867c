#include "tracker/model/shape_output.h"

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/geometry/rotation.h"
#include "core/io/csv_table.h"
#include "core/io/json_fields.h"
#include "core/io/option_fields.h"
#include "core/io/output_folder.h"
#include "core/io/ply.h"
#include "core/io/text_file.h"
#include "tracker/model/alignment_picture.h"

namespace sfsat {
namespace {

std::array<uint8_t, 3> Rgb8(const Eigen::Vector3f& c) {
  auto q = [](float x) { return static_cast<uint8_t>(std::clamp(x, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return {q(c.x()), q(c.y()), q(c.z())};
}

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json GridJson(const VisualHull& hull) {
  const VoxelGrid& g = hull.grid;
  return {{"voxel_size_m", g.voxel_size_m},
          {"grid_origin_m", Vector(g.origin_in_world)},
          {"grid_dims", {g.dims.x(), g.dims.y(), g.dims.z()}},
          {"num_views", hull.num_views},
          {"num_occupied_voxels", hull.num_occupied_voxels},
          {"num_surface_voxels", hull.num_surface_voxels},
          {"volume_m3", hull.volume_m3},
          {"carve_time_s", hull.carve_time_s},
          {"total_time_s", hull.total_time_s}};
}

nlohmann::json SummaryOf(const ReferenceAlignmentSummary& s) {
  return {{"initial_cost", s.initial_cost},
          {"final_cost", s.final_cost},
          {"cost_per_term", s.cost_per_term},
          {"lm_iterations", s.num_lm_iterations},
          {"outer_iterations", s.num_outer_iterations},
          {"forward_visible", s.num_forward_visible},
          {"backward_visible", s.num_backward_visible},
          {"converged", s.converged},
          {"time_s", s.time_s}};
}

Status WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) return Status::Error(path + ": cannot write");
  return Status::Ok();
}

std::string MotionsCsv(const TurntableShape& shape) {
  std::string csv = std::string(kMotionsCsvHeader) + "\n";
  for (const TurntableFrameMotion& f : shape.alignment.frames) {
    std::vector<double> values;
    for (const Rigid3d* m : {&f.frame_from_reference, &f.direct_frame_from_reference}) {
      const Eigen::Vector3d aa = AngleAxisFromQuaternion(m->rotation);
      values.insert(values.end(), {aa.x(), aa.y(), aa.z(), m->translation.x(), m->translation.y(),
                                   m->translation.z()});
    }
    values.push_back(f.alignment.initial_cost);
    values.push_back(f.alignment.final_cost);
    csv += std::to_string(f.frame);
    for (double v : values) {
      csv += ',';
      csv += FormatShortest(v);
    }
    for (int v : {f.alignment.num_lm_iterations, f.alignment.num_outer_iterations,
                  f.alignment.num_forward_visible, f.alignment.num_backward_visible, f.num_csps,
                  f.num_points}) {
      csv += ',';
      csv += std::to_string(v);
    }
    csv += "\n";
  }
  return csv;
}

Status WriteHullPly(const std::string& path, const VisualHull& hull, const PlyWriteOptions& base,
                    const std::string& what) {
  PlyMesh mesh;
  const VoxelGrid& g = hull.grid;
  mesh.positions.reserve(hull.num_occupied_voxels);
  for (int z = 0; z < g.dims.z(); ++z) {
    for (int y = 0; y < g.dims.y(); ++y) {
      for (int x = 0; x < g.dims.x(); ++x) {
        if (g.occupancy[g.Index(x, y, z)] != 0)
          mesh.positions.push_back(g.Center(x, y, z).cast<float>());
      }
    }
  }
  PlyWriteOptions options = base;
  options.comments = {"sfsat model shape: " + what +
                          ": centres of the occupied voxels (metres, reference frame, Z up)",
                      "grid: see summary.json (voxel_size_m, grid_origin_m = centre of voxel 0, "
                      "grid_dims)"};
  return WritePly(path, mesh, options);
}

}  // namespace

nlohmann::json TurntableShapeSummaryJson(const TurntableShape& shape) {
  using nlohmann::json;
  const TurntableAlignment& a = shape.alignment;
  json frames = json::array();
  for (const TurntableFrameMotion& f : a.frames) {
    json entry = {{"frame", f.frame},
                  {"num_hull_voxels", f.num_hull_voxels},
                  {"num_csps", f.num_csps},
                  {"num_points", f.num_points},
                  {"prepare_time_s", f.prepare_time_s},
                  {"alignment", SummaryOf(f.alignment)}};
    frames.push_back(entry);
  }
  json edges = json::array();
  for (const TurntableEdge& e : a.neighbour_edges) {
    edges.push_back({{"from_frame", a.frames[e.from].frame},
                     {"to_frame", a.frames[e.to].frame},
                     {"alignment", SummaryOf(e.alignment)}});
  }
  const LoopClosureReport& l = a.loop_closure;
  json loop = {{"applied", l.applied},
               {"num_edges", l.num_edges},
               {"loop_rotation_deg_before", l.loop_rotation_deg_before},
               {"loop_translation_mm_before", l.loop_translation_mm_before},
               {"max_edge_rotation_deg_after", l.max_edge_rotation_deg_after},
               {"max_edge_translation_mm_after", l.max_edge_translation_mm_after},
               {"worst_edge_from_frame", l.worst_edge_from_frame},
               {"worst_edge_to_frame", l.worst_edge_to_frame},
               {"rms_edge_rotation_deg_before", l.rms_edge_rotation_deg_before},
               {"rms_edge_translation_mm_before", l.rms_edge_translation_mm_before},
               {"rms_edge_rotation_deg_after", l.rms_edge_rotation_deg_after},
               {"rms_edge_translation_mm_after", l.rms_edge_translation_mm_after},
               {"solver_initial_cost", l.solver.initial_cost},
               {"solver_final_cost", l.solver.final_cost},
               {"solver_iterations", l.solver.num_iterations}};
  if (a.loop_edge) loop["loop_edge"] = SummaryOf(a.loop_edge->alignment);
  json coarse = nullptr;
  if (a.coarse_search) {
    const CoarseYawSearchResult& c = *a.coarse_search;
    json candidates = json::array();
    for (const CoarseYawCandidate& k : c.candidates) {
      json candidate = {{"start_yaw_deg", k.start_yaw_deg},
                        {"refined_yaw_deg", k.refined_yaw_deg},
                        {"cost_per_term", k.cost_per_term}};
      if (k.fully_aligned) {
        candidate["final_yaw_deg"] = k.final_yaw_deg;
        candidate["final_cost_per_term"] = k.final_cost_per_term;
      }
      candidates.push_back(candidate);
    }
    coarse = {{"best_yaw_deg", c.candidates[c.best].final_yaw_deg},
              {"ambiguity_ratio",
               std::isfinite(c.ambiguity_ratio) ? json(c.ambiguity_ratio) : json(nullptr)},
              {"time_s", c.time_s},
              {"candidates", candidates}};
  }
  const SilhouetteCoverage& cov = shape.coverage;
  json summary = {{"format", kShapeFormatName},
                  {"version", kShapeFormatVersion},
                  {"frames_used", shape.frames},
                  {"reference_frame", shape.frames.front()},
                  {"num_cameras", shape.hull.num_views / std::max<size_t>(1, shape.frames.size())},
                  {"reference_centroid_m", Vector(a.reference_centroid_m)},
                  {"hull", GridJson(shape.hull)},
                  {"surface",
                   {{"num_points", shape.surface.positions_m.size()},
                    {"num_unseen", shape.surface.num_unseen},
                    {"time_s", shape.surface.time_s}}},
                  {"coverage",
                   {{"mean_fraction", cov.mean_fraction},
                    {"min_fraction", cov.min_fraction},
                    {"min_view", cov.min_view},
                    {"frame_mean_fraction", cov.frame_mean},
                    {"time_s", cov.time_s}}},
                  {"self_checks",
                   {{"reference_local_contrast", shape.reference_local_contrast},
                    {"median_csps_per_frame", shape.median_csps_per_frame}}},
                  {"coarse_search", coarse},
                  {"loop_closure", loop},
                  {"frames", frames},
                  {"neighbour_edges", edges},
                  {"warnings", shape.warnings},
                  {"timing",
                   {{"prepare_time_s", a.prepare_time_s},
                    {"align_time_s", a.align_time_s},
                    {"alignment_wall_time_s", a.total_time_s},
                    {"refine_time_s", shape.refine_time_s},
                    {"tolerant_refine_time_s", shape.tolerant_refine_time_s},
                    {"surface_time_s", shape.surface.time_s},
                    {"coverage_time_s", cov.time_s},
                    {"total_time_s", shape.total_time_s}}}};
  if (shape.tolerant_hull) summary["hull_tolerant"] = GridJson(*shape.tolerant_hull);
  return summary;
}

Status WriteTurntableShape(const std::string& dir, const TurntableShape& shape,
                           const TurntableShapeOptions& options, const ShapeOutputOptions& output) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create directory: " + ec.message());
  // Incomplete from here until the marker is written last.
  std::filesystem::remove(std::filesystem::path(dir) / kOutputMarkerFile, ec);
  SFSAT_RETURN_IF_ERROR(WriteText(dir + "/motions.csv", MotionsCsv(shape)));

  PlyWriteOptions ply;
  ply.binary = output.binary_ply;
  {
    PlyMesh mesh;
    const ShapeSurface& s = shape.surface;
    for (size_t i = 0; i < s.positions_m.size(); ++i) {
      mesh.positions.push_back(s.positions_m[i].cast<float>());
      mesh.normals.push_back(s.normals[i].cast<float>());
      mesh.colors.push_back(Rgb8(s.colors_rgb[i]));
      mesh.labels.push_back(s.num_views[i]);
    }
    PlyWriteOptions o = ply;
    o.label_property = "num_views";
    o.comments = {
        "sfsat model shape: body shape, surface voxel centres of the refined hull "
        "(metres, reference frame, Z up) with outward normals and colors",
        "num_views: views averaged for the color (0: seen by none, grey)"};
    SFSAT_RETURN_IF_ERROR(WritePly(dir + "/shape.ply", mesh, o));
  }
  SFSAT_RETURN_IF_ERROR(WriteHullPly(dir + "/hull.ply", shape.hull, ply, "refined hull"));
  if (shape.tolerant_hull) {
    SFSAT_RETURN_IF_ERROR(WriteHullPly(dir + "/hull_tolerant.ply", *shape.tolerant_hull, ply,
                                       "tolerant refined hull (max_missed_views " +
                                           std::to_string(options.tolerant_max_missed_views) +
                                           ")"));
  }
  {
    PlyMesh mesh;
    const int n = static_cast<int>(shape.alignment.frames.size());
    for (int j = 0; j < n; ++j) {
      const TurntableFrameMotion& f = shape.alignment.frames[j];
      const Rigid3d reference_from_frame = f.frame_from_reference.Inverse();
      const cv::Vec3b rgb = FrameColorRgb(j, n);
      for (const ColoredSurfacePoint& csp : f.csps) {
        mesh.positions.push_back((reference_from_frame * csp.position_in_world).cast<float>());
        mesh.colors.push_back({rgb[0], rgb[1], rgb[2]});
        mesh.labels.push_back(f.frame);
      }
    }
    PlyWriteOptions o = ply;
    o.label_property = "frame";
    o.comments = {
        "sfsat model shape: the CSPs of every frame mapped into the reference frame "
        "(metres, Z up), colored by frame (red = reference ... magenta = last)"};
    SFSAT_RETURN_IF_ERROR(WritePly(dir + "/csps_aligned.ply", mesh, o));
  }
  const std::string picture_path = dir + "/alignment.png";
  if (!cv::imwrite(picture_path, AlignmentPicture(shape.alignment))) {
    return Status::Error(picture_path + ": cannot write");
  }
  nlohmann::json summary = TurntableShapeSummaryJson(shape);
  summary["sequence"] = output.sequence;
  SFSAT_RETURN_IF_ERROR(WriteText(dir + "/summary.json", JsonText(summary) + "\n"));
  nlohmann::json config = {{"format", kShapeFormatName},        {"version", kShapeFormatVersion},
                           {"sequence", output.sequence},       {"frames", shape.frames},
                           {"options", OptionsToJson(options)}, {"provenance", output.provenance}};
  SFSAT_RETURN_IF_ERROR(WriteText(dir + "/config.json", JsonText(config) + "\n"));
  return WriteOutputMarker(dir, "shape");
}

}  // namespace sfsat
