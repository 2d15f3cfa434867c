#include "apps/pipeline/evaluate_hull.h"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"
#include "core/sequence/sequence.h"
#include "metrics/report/metrics_json.h"
#include "metrics/shape/hull_evaluation.h"
#include "metrics/shape/reference_mesh.h"
#include "tracker/sfs/frame_hull.h"

namespace sfsat {

StatusOr<HullEvaluationRun> RunHullEvaluation(const EvalHullOptions& o) {
  HullEvaluationRun run;
  SFSAT_ASSIGN_OR_RETURN(const HullRunOptions hull_options, HullRunOptionsFrom(o.options));
  HullPipelineOptions pipeline = ToHullPipelineOptions(hull_options);
  pipeline.color_surface_voxels = false;  // not scored
  HullEvaluationOptions evaluation_options;
  evaluation_options.mesh_sampling.spacing_m = o.mesh_spacing_mm * 1e-3;
  evaluation_options.inside.tolerance_voxels = o.inside_tolerance_voxels;
  SFSAT_RETURN_IF_ERROR(evaluation_options.Check().WithContext("sfsat eval hull options"));

  const OutputFolderOptions output{.kind = "hull evaluation",
                                   .inputs = {o.sequence, o.mesh, o.options.config_file},
                                   .force = o.force};
  if (!o.output.empty()) SFSAT_RETURN_IF_ERROR(CheckOutputTarget(o.output, output));
  SFSAT_ASSIGN_OR_RETURN(const SequenceReader reader, SequenceReader::Open(o.sequence));
  if (o.frame < 0 || o.frame >= reader.info().num_frames) {
    return Status::Error("--frame " + std::to_string(o.frame) + " is out of range: " + o.sequence +
                         " has " + std::to_string(reader.info().num_frames) + " frames");
  }
  // Ground truth first: fail before the expensive part when it is missing.
  ReferenceMesh reference;
  if (!o.mesh.empty()) {
    reference.path = o.mesh;
    SFSAT_ASSIGN_OR_RETURN(reference.mesh, ReadTriangleMeshPly(o.mesh));
  } else {
    SFSAT_ASSIGN_OR_RETURN(reference, LoadReferenceMeshForFrame(o.sequence, o.frame));
  }
  std::cerr << "eval hull: reference " << reference.path << " ("
            << ReferenceMeshSourceName(reference.source) << ", " << reference.mesh.triangles.size()
            << " triangles)\n";
  if (reference.source == ReferenceMeshSource::kPosedByPartMotion) {
    std::cerr << "eval hull: warning: no per-frame mesh; the reference pose mesh is moved part "
                 "by part, approximate near joints\n";
  }

  SFSAT_ASSIGN_OR_RETURN(const HullResult hull, ComputeFrameHull(reader, o.frame, pipeline));
  if (hull.hull.num_occupied_voxels == 0) {
    return Status::Error("the visual hull of frame " + std::to_string(o.frame) +
                         " is empty (nothing to score)" +
                         (hull.hull.empty_because_of_silhouettes
                              ? std::string(": a silhouette is empty or the cones do not meet")
                              : std::string()));
  }

  // Adapt the tracker's grid (origin = centre of voxel 0) to metrics' view
  // (origin = its minimum corner); both index i + nx (j + ny k).
  const VoxelGrid& grid = hull.hull.grid;
  HullEvaluationInput input;
  input.hull.geometry.origin_m =
      grid.origin_in_world - Eigen::Vector3d::Constant(0.5 * grid.voxel_size_m);
  input.hull.geometry.voxel_size_m = grid.voxel_size_m;
  input.hull.geometry.dims = grid.dims;
  input.hull.occupancy = grid.occupancy.data();
  input.surface_points_m.reserve(hull.hull.surface_voxels.size());
  for (const Eigen::Vector3i& v : hull.hull.surface_voxels) {
    input.surface_points_m.push_back(grid.Center(v));
  }
  for (const ColoredSurfacePoint& csp : hull.csps.points) {
    input.csp_positions_m.push_back(csp.position_in_world);
    input.csp_colors_rgb.push_back(csp.color_rgb.cast<double>());
  }
  SFSAT_ASSIGN_OR_RETURN(const HullEvaluation evaluation,
                         EvaluateHull(reference.mesh, input, evaluation_options));

  nlohmann::json metrics = HullEvaluationToJson(evaluation);
  metrics["sequence"] = o.sequence;
  metrics["frame"] = o.frame;
  const double voxel_size_mm = pipeline.hull.voxel_size_m * 1e3;
  const bool conservative = pipeline.hull.carving == CarvingMode::kConservative;
  metrics["voxel_size_mm"] = voxel_size_mm;
  metrics["carving"] = conservative ? "conservative" : "centre";
  metrics["reference"]["mesh_path"] = reference.path;
  metrics["reference"]["mesh_source"] = ReferenceMeshSourceName(reference.source);
  metrics["hull"]["hull_time_s"] = hull.hull.total_time_s;
  metrics["hull"]["pipeline_time_s"] = hull.total_time_s;
  if (evaluation.has_csps) metrics["csp"]["csp_time_s"] = hull.csps.time_s;

  run.table = FormatMetricTable(o.sequence + "  frame " + std::to_string(o.frame) + "  voxel " +
                                    FormatFixed(voxel_size_mm, 1) + " mm" +
                                    (conservative ? "  conservative" : ""),
                                HullEvaluationRows(evaluation));
  if (evaluation.iou.reference_exceeds_grid) {
    std::cerr << "eval hull: warning: the reference mesh extends beyond the hull's grid\n";
  }
  if (!o.output.empty()) {
    SFSAT_ASSIGN_OR_RETURN(OutputFolder folder, OutputFolder::Prepare(o.output, output));
    SFSAT_RETURN_IF_ERROR(WriteTextFile(folder.path() + "/metrics.json", JsonText(metrics) + "\n"));
    nlohmann::json summary = HullSummaryJson(hull, pipeline);
    summary["sequence"] = o.sequence;
    SFSAT_RETURN_IF_ERROR(WriteTextFile(folder.path() + "/summary.json", JsonText(summary) + "\n"));
    SFSAT_RETURN_IF_ERROR(folder.Commit());
    std::cerr << "eval hull: wrote " << o.output << "/metrics.json\n";
  }
  run.metrics = std::move(metrics);
  return run;
}
}  // namespace sfsat
