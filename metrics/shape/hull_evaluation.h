// EvaluateHull: every single-frame SFS metric of a visual hull and its CSPs
// against the reference mesh of that frame, in one call (what `sfsat eval hull`
// reports). The mesh is sampled once and its surface-distance structure built
// once; all metrics share them.
//
// Inputs in metres, world frame; colors RGB in [0, 1].
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/util/status.h"
#include "metrics/shape/csp_metrics.h"
#include "metrics/shape/shape_metrics.h"
#include "metrics/shape/surface_sampling.h"
#include "metrics/shape/triangle_mesh.h"
#include "metrics/shape/voxel_grid_view.h"

namespace sfsat {

struct HullEvaluationOptions {
  // Samples of the reference surface for mesh -> estimate Chamfer and for the
  // inside fraction. Default: one sample per 2 mm x 2 mm (about 500k for an
  // adult body of ~1.9 m^2, capped at max_samples).
  SurfaceSamplingOptions mesh_sampling = [] {
    SurfaceSamplingOptions o;
    o.spacing_m = 0.002;
    o.max_samples = 1000000;
    return o;
  }();
  InsideFractionOptions inside;
  Status Check() const;
};

struct HullEvaluationInput {
  VoxelGridView hull;                             // occupancy of the carved hull
  std::vector<Eigen::Vector3d> surface_points_m;  // surface voxel centres of the hull
  std::vector<Eigen::Vector3d> csp_positions_m;   // may be empty (no CSP metrics)
  std::vector<Eigen::Vector3d> csp_colors_rgb;    // empty, or one per CSP
};

struct HullEvaluation {
  VoxelIouResult iou;
  ChamferResult surface_chamfer;  // hull surface voxel centres <-> mesh
  InsideFractionResult inside;
  bool has_csps = false;
  CspMetrics csp;
  ChamferResult csp_chamfer;  // CSPs <-> mesh (how well CSPs cover the surface)
  int64_t num_mesh_samples = 0;
  double mesh_area_m2 = 0.0;
  double time_s = 0.0;
};

StatusOr<HullEvaluation> EvaluateHull(const TriangleMesh& reference,
                                      const HullEvaluationInput& input,
                                      const HullEvaluationOptions& options = {});

}  // namespace sfsat
