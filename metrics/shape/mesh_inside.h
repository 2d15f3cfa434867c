// Inside / outside of a closed triangle mesh: a per-point test and a
// voxelization onto an occupancy grid (the reference for voxel IoU).
//
// Both use the nonzero winding rule, so a union of overlapping, each
// consistently oriented, closed components (how avatars are often built) is
// handled, and so is a component with inverted orientation.
//  - GeneralizedWindingNumber: the sum of the solid angles of the triangles seen
//    from p over 4 pi (Jacobson et al. 2013). Exact and robust, O(F) per point:
//    the oracle, and for a handful of points.
//  - VoxelizeMesh: casts one ray per (x, y) column of voxel centres along +z,
//    collects signed crossings (+1 entering through a downward-facing triangle,
//    -1 leaving) and marks a voxel occupied when the winding below its centre is
//    nonzero. Edge and vertex hits are resolved by a symbolic perturbation of the
//    column point shared by the triangles on both sides of every edge, so a
//    watertight mesh gives balanced crossings in every column.
#pragma once

#include <Eigen/Core>

#include "core/util/status.h"
#include "metrics/shape/triangle_mesh.h"
#include "metrics/shape/voxel_grid_view.h"

namespace sfsat {

// ~ +1 inside an outward-oriented closed surface, ~0 outside (-1 inside an
// inward-oriented one). mesh must pass Check().
double GeneralizedWindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p);
// |winding number| > 0.5.
bool PointInsideMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p);

struct VoxelizationSummary {
  int64_t num_occupied = 0;
  // Columns whose crossings do not sum to zero: the mesh is not watertight
  // there (0 for a closed mesh). Such a column's voxels above an unmatched
  // crossing are unreliable.
  int num_unbalanced_columns = 0;
};

// Occupancy of the voxels whose centres are inside the mesh, on `geometry`.
// Fails on an invalid mesh or geometry.
StatusOr<OccupancyGrid> VoxelizeMesh(const TriangleMesh& mesh, const VoxelGridGeometry& geometry,
                                     VoxelizationSummary* summary = nullptr);

}  // namespace sfsat
