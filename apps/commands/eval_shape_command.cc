// sfsat eval shape SHAPE_DIR TURNTABLE_SEQ [-o DIR]: scores the output of
// `sfsat model shape` (docs/shape_format.md) against the sequence's gt/
// (metrics/shape/turntable_shape_evaluation.h): the recovered motions per
// frame, the loop-closure errors, the refined (and tolerant) hull against the
// true surface of the reference frame, the shape's colors, and side by side the
// single-frame hull of the reference frame at the same voxel size and carving.
// Prints a table; with -o writes DIR/metrics.json.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/command_flags.h"
#include "apps/eval_subcommands.h"
#include "core/ground_truth/ground_truth.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"
#include "core/sequence/sequence.h"
#include "metrics/report/metrics_json.h"
#include "metrics/shape/reference_mesh.h"
#include "metrics/shape/turntable_shape_evaluation.h"
#include "tracker/sfs/frame_hull.h"

namespace sfsat {
namespace {

struct EvalShapeOptions {
  std::string shape;
  std::string sequence;
  std::string output;
  double mesh_spacing_mm = 2.0;
  int threads = 2;
  bool force = false;
};

// The single-frame hull of the reference frame with the refined hull's grid
// settings (config.json options.refinement).
StatusOr<HullResult> SingleFrameHull(const SequenceReader& reader, const ShapeDirectory& shape,
                                     int threads) {
  HullPipelineOptions options;
  options.compute_edges = false;
  options.compute_csps = false;
  options.color_surface_voxels = true;
  options.hull.num_threads = threads;
  options.prepare.num_threads = threads;
  const nlohmann::json refinement = shape.config.value("options", nlohmann::json::object())
                                        .value("refinement", nlohmann::json::object());
  options.hull.voxel_size_m = refinement.value("voxel_size_m", shape.hull.geometry.voxel_size_m);
  options.hull.carving = refinement.value("carving", std::string()) == "conservative"
                             ? CarvingMode::kConservative
                             : CarvingMode::kVoxelCentre;
  options.hull.conservative_margin_px =
      refinement.value("conservative_margin_px", options.hull.conservative_margin_px);
  return ComputeFrameHull(reader, shape.motions.front().frame, options);
}

Status RunEvalShape(const EvalShapeOptions& o) {
  SFSAT_ASSIGN_OR_RETURN(const ShapeDirectory shape, ReadShapeDirectory(o.shape));
  SFSAT_ASSIGN_OR_RETURN(const SequenceReader reader, SequenceReader::Open(o.sequence));
  SFSAT_ASSIGN_OR_RETURN(const GroundTruth gt, ReadGroundTruthTables(o.sequence + "/gt"));
  const int reference = shape.motions.front().frame;
  std::vector<Rigid3d> truth;
  for (const ShapeMotionRow& row : shape.motions) {
    if (row.frame >= static_cast<int>(gt.frames.size())) {
      return Status::Error(o.shape + "/motions.csv: frame " + std::to_string(row.frame) +
                           " is not in " + o.sequence + "/gt (" + std::to_string(gt.frames.size()) +
                           " frames)");
    }
    // The torso's motion (on a turntable every part shares it).
    truth.push_back(gt.frames[row.frame].part_motion[0] *
                    gt.frames[reference].part_motion[0].Inverse());
  }
  SFSAT_ASSIGN_OR_RETURN(const ReferenceMesh mesh,
                         LoadReferenceMeshForFrame(o.sequence, reference));
  std::cerr << "eval shape: reference " << mesh.path << " (" << ReferenceMeshSourceName(mesh.source)
            << ")\n";
  std::cerr << "eval shape: single-frame hull of frame " << reference << "\n";
  SFSAT_ASSIGN_OR_RETURN(const HullResult single, SingleFrameHull(reader, shape, o.threads));
  if (single.hull.num_occupied_voxels == 0) {
    return Status::Error("the single-frame hull of frame " + std::to_string(reference) +
                         " is empty");
  }
  TurntableShapeEvaluationInput input;
  input.shape = &shape;
  input.true_motions = truth;
  input.reference_mesh = &mesh.mesh;
  const VoxelGrid& grid = single.hull.grid;
  input.single_frame.hull.geometry.origin_m =
      grid.origin_in_world - Eigen::Vector3d::Constant(0.5 * grid.voxel_size_m);
  input.single_frame.hull.geometry.voxel_size_m = grid.voxel_size_m;
  input.single_frame.hull.geometry.dims = grid.dims;
  input.single_frame.hull.occupancy = grid.occupancy.data();
  for (size_t i = 0; i < single.hull.surface_voxels.size(); ++i) {
    input.single_frame.surface_points_m.push_back(grid.Center(single.hull.surface_voxels[i]));
    input.single_frame.surface_colors_rgb.push_back(single.surface_voxel_colors[i].cast<double>());
  }
  HullEvaluationOptions evaluation_options;
  evaluation_options.mesh_sampling.spacing_m = o.mesh_spacing_mm * 1e-3;
  SFSAT_RETURN_IF_ERROR(evaluation_options.Check().WithContext("sfsat eval shape options"));
  std::cerr << "eval shape: scoring\n";
  SFSAT_ASSIGN_OR_RETURN(const TurntableShapeEvaluation evaluation,
                         EvaluateTurntableShape(input, evaluation_options));
  nlohmann::json metrics = TurntableShapeEvaluationToJson(evaluation, shape);
  metrics["shape_dir"] = o.shape;
  metrics["sequence"] = o.sequence;
  metrics["reference_frame"] = reference;
  metrics["voxel_size_mm"] = shape.hull.geometry.voxel_size_m * 1e3;
  metrics["reference"] = {{"mesh_path", mesh.path},
                          {"mesh_source", ReferenceMeshSourceName(mesh.source)}};
  std::cout << TurntableShapeEvaluationTable(
      evaluation, shape,
      o.sequence + "  reference frame " + std::to_string(reference) + "  voxel " +
          FormatFixed(shape.hull.geometry.voxel_size_m * 1e3, 1) + " mm");
  if (!o.output.empty()) {
    SFSAT_RETURN_IF_ERROR(WriteJsonOutputFolder(
        o.output, {.kind = "shape evaluation", .inputs = {o.shape, o.sequence}, .force = o.force},
        "metrics.json", metrics));
    std::cerr << "eval shape: wrote " << o.output << "/metrics.json\n";
  }
  return Status::Ok();
}

void SetUpEvalShape(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<EvalShapeOptions>();
  cmd.add_option("shape", o->shape, "Output directory of sfsat model shape")->required();
  cmd.add_option("sequence", o->sequence, "The turntable sequence (with gt/)")->required();
  cmd.add_option("-o,--output", o->output, "Write metrics.json here");
  AddForceFlag(cmd, &o->force);
  cmd.add_option("--mesh-spacing-mm", o->mesh_spacing_mm,
                 "Spacing of the reference surface samples (mm)")
      ->capture_default_str();
  cmd.add_option("--threads", o->threads, "Worker threads")->capture_default_str();
  *action = [o]() { return RunEvalShape(*o); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_EVAL_SUBCOMMAND(shape,
                               "Score a body shape (sfsat model shape) and its turntable motions "
                               "against gt/",
                               ::sfsat::SetUpEvalShape);
