#include "metrics/shape/csp_metrics.h"

#include <cmath>
#include <string>

namespace sfsat {

Status CspMetricsOptions::Check() const {
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m)) {
    return Status::Error("CspMetricsOptions.voxel_size_m must be positive, got " +
                         std::to_string(voxel_size_m));
  }
  return Status::Ok();
}

StatusOr<CspMetrics> ComputeCspMetrics(const std::vector<Eigen::Vector3d>& positions_m,
                                       const std::vector<Eigen::Vector3d>& colors_rgb,
                                       const TriangleMesh& mesh, const MeshSurfaceDistance& surface,
                                       const CspMetricsOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check());
  if (positions_m.empty()) return Status::Error("CSP metrics: no CSPs");
  if (!colors_rgb.empty() && colors_rgb.size() != positions_m.size()) {
    return Status::Error("CSP metrics: " + std::to_string(colors_rgb.size()) + " colors for " +
                         std::to_string(positions_m.size()) + " CSPs");
  }
  if (surface.num_triangles() != static_cast<int>(mesh.triangles.size())) {
    return Status::Error("CSP metrics: the surface-distance structure was built from another mesh");
  }
  CspMetrics result;
  result.num_csps = static_cast<int64_t>(positions_m.size());
  result.has_color = !colors_rgb.empty() && mesh.has_colors();
  std::vector<double> distances(positions_m.size());
  int64_t within_one = 0, within_two = 0;
  Eigen::Vector3d abs_sum = Eigen::Vector3d::Zero(), signed_sum = Eigen::Vector3d::Zero();
  double euclidean_sum = 0.0;
  for (size_t i = 0; i < positions_m.size(); ++i) {
    if (!positions_m[i].allFinite()) {
      return Status::Error("CSP metrics: CSP " + std::to_string(i) + " has a non-finite position");
    }
    const SurfaceHit hit = surface.Closest(positions_m[i]);
    distances[i] = hit.distance_m;
    within_one += hit.distance_m <= options.voxel_size_m;
    within_two += hit.distance_m <= 2.0 * options.voxel_size_m;
    if (!result.has_color) continue;
    if (!colors_rgb[i].allFinite()) {
      return Status::Error("CSP metrics: CSP " + std::to_string(i) + " has a non-finite color");
    }
    const Eigen::Vector3i& f = mesh.triangles[hit.triangle];
    const Eigen::Vector3d truth = hit.barycentric[0] * mesh.colors_rgb[f[0]] +
                                  hit.barycentric[1] * mesh.colors_rgb[f[1]] +
                                  hit.barycentric[2] * mesh.colors_rgb[f[2]];
    const Eigen::Vector3d error = colors_rgb[i] - truth;
    abs_sum += error.cwiseAbs();
    signed_sum += error;
    euclidean_sum += error.norm();
  }
  const double n = static_cast<double>(positions_m.size());
  result.distance = ComputeDistanceStats(distances);
  result.within_one_voxel_fraction = within_one / n;
  result.within_two_voxels_fraction = within_two / n;
  if (result.has_color) {
    result.color_mean_abs_error_rgb = abs_sum / n;
    result.color_mean_signed_error_rgb = signed_sum / n;
    result.color_mean_abs_error = result.color_mean_abs_error_rgb.mean();
    result.color_mean_euclidean_error = euclidean_sum / n;
    result.color_mean_euclidean_error_8bit = 255.0 * result.color_mean_euclidean_error;
  }
  return result;
}

}  // namespace sfsat
