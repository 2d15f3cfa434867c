#include "metrics/shape/shape_metrics.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "metrics/shape/mesh_inside.h"
#include "metrics/shape/point_kd_tree.h"

namespace sfsat {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string Describe(const VoxelGridGeometry& g) {
  std::ostringstream s;
  s << "origin_m (" << g.origin_m.transpose() << "), voxel_size_m " << g.voxel_size_m << ", dims ("
    << g.dims.transpose() << ")";
  return s.str();
}

}  // namespace

StatusOr<ChamferResult> ComputeChamfer(const std::vector<Eigen::Vector3d>& estimate_points_m,
                                       const MeshSurfaceDistance& surface,
                                       const std::vector<Eigen::Vector3d>& mesh_samples_m) {
  const auto start = std::chrono::steady_clock::now();
  if (estimate_points_m.empty()) return Status::Error("Chamfer: the estimate has no points");
  if (mesh_samples_m.empty()) return Status::Error("Chamfer: no mesh surface samples");
  StatusOr<PointKdTree> tree = PointKdTree::Build(estimate_points_m);
  if (!tree.ok()) return tree.status().WithContext("Chamfer: estimate");

  std::vector<double> estimate_to_mesh(estimate_points_m.size());
  for (size_t i = 0; i < estimate_points_m.size(); ++i) {
    estimate_to_mesh[i] = surface.Closest(estimate_points_m[i]).distance_m;
  }
  std::vector<double> mesh_to_estimate(mesh_samples_m.size());
  for (size_t i = 0; i < mesh_samples_m.size(); ++i) {
    mesh_to_estimate[i] = tree->Nearest(mesh_samples_m[i]).distance_m;
  }
  ChamferResult result;
  result.estimate_to_mesh = ComputeDistanceStats(estimate_to_mesh);
  result.mesh_to_estimate = ComputeDistanceStats(mesh_to_estimate);
  result.symmetric = ComputeMixtureDistanceStats(estimate_to_mesh, mesh_to_estimate);
  result.time_s = SecondsSince(start);
  return result;
}

StatusOr<ChamferResult> ComputeChamfer(const std::vector<Eigen::Vector3d>& estimate_points_m,
                                       const TriangleMesh& mesh,
                                       const SurfaceSamplingOptions& sampling) {
  const auto start = std::chrono::steady_clock::now();
  SFSAT_ASSIGN_OR_RETURN(const MeshSurfaceDistance surface, MeshSurfaceDistance::Build(mesh));
  SFSAT_ASSIGN_OR_RETURN(const SurfaceSamples samples, SampleSurface(mesh, sampling));
  SFSAT_ASSIGN_OR_RETURN(ChamferResult result,
                         ComputeChamfer(estimate_points_m, surface, samples.points_m));
  result.time_s = SecondsSince(start);
  return result;
}

StatusOr<VoxelIouResult> ComputeVoxelIou(const VoxelGridView& estimate,
                                         const VoxelGridView& reference) {
  SFSAT_RETURN_IF_ERROR(estimate.Check().WithContext("voxel IoU: estimate"));
  SFSAT_RETURN_IF_ERROR(reference.Check().WithContext("voxel IoU: reference"));
  if (!estimate.geometry.SameAs(reference.geometry)) {
    return Status::Error("voxel IoU: mismatched grids: estimate has " +
                         Describe(estimate.geometry) + ", reference has " +
                         Describe(reference.geometry));
  }
  VoxelIouResult result;
  const int64_t n = estimate.geometry.num_voxels();
  for (int64_t i = 0; i < n; ++i) {
    const bool e = estimate.occupancy[i] != 0;
    const bool r = reference.occupancy[i] != 0;
    result.estimate_voxels += e;
    result.reference_voxels += r;
    result.intersection_voxels += e && r;
    result.union_voxels += e || r;
  }
  if (result.union_voxels == 0) {
    return Status::Error("voxel IoU: undefined, both the estimate and the reference are empty");
  }
  const double voxel_volume_m3 = std::pow(estimate.geometry.voxel_size_m, 3);
  result.iou = static_cast<double>(result.intersection_voxels) / result.union_voxels;
  result.estimate_volume_m3 = result.estimate_voxels * voxel_volume_m3;
  result.reference_volume_m3 = result.reference_voxels * voxel_volume_m3;
  if (result.reference_voxels > 0) {
    result.reference_covered_fraction =
        static_cast<double>(result.intersection_voxels) / result.reference_voxels;
  }
  if (result.estimate_voxels > 0) {
    result.estimate_precision =
        static_cast<double>(result.intersection_voxels) / result.estimate_voxels;
  }
  return result;
}

StatusOr<VoxelIouResult> ComputeVoxelIou(const VoxelGridView& estimate,
                                         const TriangleMesh& reference) {
  SFSAT_RETURN_IF_ERROR(estimate.Check().WithContext("voxel IoU: estimate"));
  VoxelizationSummary summary;
  SFSAT_ASSIGN_OR_RETURN(const OccupancyGrid reference_grid,
                         VoxelizeMesh(reference, estimate.geometry, &summary));
  SFSAT_ASSIGN_OR_RETURN(VoxelIouResult result, ComputeVoxelIou(estimate, reference_grid.View()));
  Eigen::Vector3d lo, hi;
  MeshBounds(reference, &lo, &hi);
  const Eigen::Vector3d grid_lo = estimate.geometry.origin_m;
  const Eigen::Vector3d grid_hi =
      grid_lo + estimate.geometry.dims.cast<double>() * estimate.geometry.voxel_size_m;
  result.reference_exceeds_grid =
      (lo.array() < grid_lo.array()).any() || (hi.array() > grid_hi.array()).any();
  result.reference_unbalanced_columns = summary.num_unbalanced_columns;
  return result;
}

Status InsideFractionOptions::Check() const {
  if (!(tolerance_voxels >= 0.0) || !(tolerance_voxels <= 10.0)) {
    return Status::Error("InsideFractionOptions.tolerance_voxels must be in [0, 10], got " +
                         std::to_string(tolerance_voxels));
  }
  return Status::Ok();
}

StatusOr<InsideFractionResult> ComputeInsideFraction(const VoxelGridView& hull,
                                                     const std::vector<Eigen::Vector3d>& points_m,
                                                     const InsideFractionOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check());
  SFSAT_RETURN_IF_ERROR(hull.Check().WithContext("inside fraction: hull"));
  if (points_m.empty()) return Status::Error("inside fraction: no surface points");
  const VoxelGridGeometry& g = hull.geometry;
  const double t = options.tolerance_voxels;
  InsideFractionResult result;
  result.tolerance_m = t * g.voxel_size_m;
  result.num_points = static_cast<int64_t>(points_m.size());
  for (const Eigen::Vector3d& p : points_m) {
    if (!p.allFinite()) return Status::Error("inside fraction: a surface point is not finite");
    const Eigen::Vector3d q = (p - g.origin_m) / g.voxel_size_m;
    const Eigen::Vector3d own = q.array().floor();
    if ((own.array() < 0.0).any() || (own.array() >= g.dims.cast<double>().array()).any()) {
      ++result.num_outside_grid;
    } else if (hull.Occupied(static_cast<int>(own.x()), static_cast<int>(own.y()),
                             static_cast<int>(own.z()))) {
      ++result.num_inside_strict;
      ++result.num_inside;
      continue;
    }
    // Tolerant test over the voxels meeting [q - t, q + t], clipped to the grid.
    Eigen::Vector3i lo, hi;
    bool empty_range = false;
    for (int a = 0; a < 3; ++a) {
      const double first = std::max(std::floor(q[a] - t), 0.0);
      const double last = std::min(std::floor(q[a] + t), g.dims[a] - 1.0);
      if (first > last) {
        empty_range = true;
        break;
      }
      lo[a] = static_cast<int>(first);
      hi[a] = static_cast<int>(last);
    }
    if (empty_range) continue;
    bool inside = false;
    for (int k = lo.z(); k <= hi.z() && !inside; ++k) {
      for (int j = lo.y(); j <= hi.y() && !inside; ++j) {
        for (int i = lo.x(); i <= hi.x() && !inside; ++i) inside = hull.Occupied(i, j, k);
      }
    }
    result.num_inside += inside;
  }
  result.inside_fraction = static_cast<double>(result.num_inside) / result.num_points;
  result.strict_inside_fraction = static_cast<double>(result.num_inside_strict) / result.num_points;
  return result;
}

}  // namespace sfsat
