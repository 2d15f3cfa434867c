// Accuracy of colored surface points (CSPs) against the reference mesh:
// distance of each CSP to the true surface, the fraction within one (and two)
// voxels, and the color error against the true surface color at the closest
// surface point (barycentric interpolation of the mesh's vertex colors).
//
// Colors are RGB in [0, 1] on both sides (convert BGR / 8-bit before calling).
// Note: rendered colors include shading, so a CSP's color differs from the
// mesh's albedo even when it is perfect; color_mean_signed_error_rgb shows
// that global bias separately from the spread.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/util/status.h"
#include "metrics/shape/distance_stats.h"
#include "metrics/shape/mesh_surface_distance.h"
#include "metrics/shape/triangle_mesh.h"

namespace sfsat {

struct CspMetricsOptions {
  // The voxel size the CSPs are judged by (that of the hull they came from).
  double voxel_size_m = 0.005;
  Status Check() const;
};

struct CspMetrics {
  int64_t num_csps = 0;
  DistanceStats distance;                   // CSP to the closest surface point
  double within_one_voxel_fraction = 0.0;   // distance <= voxel_size_m
  double within_two_voxels_fraction = 0.0;  // distance <= 2 voxel_size_m
  // Color: only when CSP colors are given and the mesh has colors.
  bool has_color = false;
  Eigen::Vector3d color_mean_abs_error_rgb = Eigen::Vector3d::Zero();     // per channel, [0, 1]
  Eigen::Vector3d color_mean_signed_error_rgb = Eigen::Vector3d::Zero();  // CSP - true
  double color_mean_abs_error = 0.0;             // mean over channels, [0, 1]
  double color_mean_euclidean_error = 0.0;       // |CSP - true| in RGB [0, 1]^3
  double color_mean_euclidean_error_8bit = 0.0;  // the same in 8-bit units (x 255)
};

// colors_rgb may be empty (no color metrics); otherwise one per position.
// Fails on an empty CSP set, a size mismatch or non-finite values.
StatusOr<CspMetrics> ComputeCspMetrics(const std::vector<Eigen::Vector3d>& positions_m,
                                       const std::vector<Eigen::Vector3d>& colors_rgb,
                                       const TriangleMesh& mesh, const MeshSurfaceDistance& surface,
                                       const CspMetricsOptions& options);

}  // namespace sfsat
