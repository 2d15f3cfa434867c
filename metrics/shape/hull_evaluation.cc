#include "metrics/shape/hull_evaluation.h"

#include <chrono>

#include "metrics/shape/mesh_surface_distance.h"

namespace sfsat {

Status HullEvaluationOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(mesh_sampling.Check());
  return inside.Check();
}

StatusOr<HullEvaluation> EvaluateHull(const TriangleMesh& reference,
                                      const HullEvaluationInput& input,
                                      const HullEvaluationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SFSAT_RETURN_IF_ERROR(options.Check());
  SFSAT_RETURN_IF_ERROR(reference.Check().WithContext("reference mesh"));
  SFSAT_RETURN_IF_ERROR(input.hull.Check().WithContext("hull"));
  HullEvaluation result;
  SFSAT_ASSIGN_OR_RETURN(const MeshSurfaceDistance surface, MeshSurfaceDistance::Build(reference));
  SFSAT_ASSIGN_OR_RETURN(const SurfaceSamples samples,
                         SampleSurface(reference, options.mesh_sampling));
  result.num_mesh_samples = samples.size();
  result.mesh_area_m2 = SurfaceArea(reference);

  SFSAT_ASSIGN_OR_RETURN(result.iou, ComputeVoxelIou(input.hull, reference));
  SFSAT_ASSIGN_OR_RETURN(result.inside,
                         ComputeInsideFraction(input.hull, samples.points_m, options.inside));
  StatusOr<ChamferResult> surface_chamfer =
      ComputeChamfer(input.surface_points_m, surface, samples.points_m);
  if (!surface_chamfer.ok()) return surface_chamfer.status().WithContext("hull surface");
  result.surface_chamfer = *surface_chamfer;

  if (!input.csp_positions_m.empty()) {
    result.has_csps = true;
    CspMetricsOptions csp_options;
    csp_options.voxel_size_m = input.hull.geometry.voxel_size_m;
    SFSAT_ASSIGN_OR_RETURN(result.csp,
                           ComputeCspMetrics(input.csp_positions_m, input.csp_colors_rgb, reference,
                                             surface, csp_options));
    StatusOr<ChamferResult> csp_chamfer =
        ComputeChamfer(input.csp_positions_m, surface, samples.points_m);
    if (!csp_chamfer.ok()) return csp_chamfer.status().WithContext("CSPs");
    result.csp_chamfer = *csp_chamfer;
  }
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace sfsat
