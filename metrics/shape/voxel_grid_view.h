// VoxelGridView: how metrics reads an occupancy grid (a visual hull, a
// voxelized reference mesh) without depending on the tracker's types; the
// caller adapts its own grid into this view (nanoflann-style adaptor).
//
// Conventions: axis-aligned grid in the world frame (metres, Z up). origin_m is
// the minimum CORNER of voxel (0, 0, 0); voxel (i, j, k) covers
//   [origin + (i, j, k) * size, origin + (i + 1, j + 1, k + 1) * size)
// and its centre is origin + ((i, j, k) + 0.5) * size. Occupancy is one byte
// per voxel, x fastest: index = i + dims.x * (j + dims.y * k); nonzero means
// occupied.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

struct VoxelGridGeometry {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  double voxel_size_m = 0.005;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();

  // OK when the origin is finite, the voxel size positive and finite, and every
  // dimension at least 1 (with fewer than 2^31 voxels).
  Status Check() const;
  int64_t num_voxels() const { return int64_t{dims.x()} * dims.y() * dims.z(); }
  int64_t Index(int i, int j, int k) const {
    return i + int64_t{dims.x()} * (j + int64_t{dims.y()} * k);
  }
  Eigen::Vector3d Centre(int i, int j, int k) const {
    return origin_m + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * voxel_size_m;
  }
  // Integer voxel coordinates of the voxel containing p (may be outside dims).
  Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d u = (p - origin_m) / voxel_size_m;
    return Eigen::Vector3i(static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())),
                           static_cast<int>(std::floor(u.z())));
  }
  bool Contains(const Eigen::Vector3i& v) const {
    return (v.array() >= 0).all() && (v.array() < dims.array()).all();
  }
  // Same origin (within 1e-9 m), voxel size (relative 1e-9) and dims.
  bool SameAs(const VoxelGridGeometry& other) const;
};

struct VoxelGridView {
  VoxelGridGeometry geometry;
  const uint8_t* occupancy = nullptr;  // geometry.num_voxels() bytes, not owned

  // Geometry OK and occupancy non-null.
  Status Check() const;
  bool Occupied(int i, int j, int k) const { return occupancy[geometry.Index(i, j, k)] != 0; }
  int64_t CountOccupied() const;
};

// An owning occupancy grid (what VoxelizeMesh returns); View() borrows it.
struct OccupancyGrid {
  VoxelGridGeometry geometry;
  std::vector<uint8_t> occupancy;
  VoxelGridView View() const { return {geometry, occupancy.data()}; }
};

}  // namespace sfsat
