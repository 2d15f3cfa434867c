// Bit-packed copy of a voxel grid's occupancy for ray marching: 4x4x4 voxel
// bricks, one 64-bit word each. A march through the byte grid touches a new
// cache line on almost every y or z step; through the bricks it reads one word
// per brick, and the whole copy (an eighth of the grid's bytes: 0.8 MB for the
// default avatar's 6.3 M voxels at 5 mm) stays in the core's cache.
//
// Conventions: voxel (x, y, z) is bit (x & 3) + 4 (y & 3) + 16 (z & 3) of brick
// (x >> 2, y >> 2, z >> 2), bricks indexed bx + bnx (by + bny bz); voxels of
// edge bricks beyond the grid are empty.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tracker/sfs/visual_hull.h"

namespace sfsat {

struct OccupancyBricks {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();        // voxels, as the grid's
  Eigen::Vector3i brick_dims = Eigen::Vector3i::Zero();  // ceil(dims / 4)
  std::vector<uint64_t> bits;

  int64_t BrickIndex(int x, int y, int z) const {
    return (x >> 2) + int64_t(brick_dims.x()) * ((y >> 2) + int64_t(brick_dims.y()) * (z >> 2));
  }
  static int BitIndex(int x, int y, int z) { return (x & 3) | (y & 3) << 2 | (z & 3) << 4; }
  // (x, y, z) must be within dims.
  bool Occupied(int x, int y, int z) const {
    return (bits[BrickIndex(x, y, z)] >> BitIndex(x, y, z)) & 1;
  }
};

// The grid's occupancy in bricks (num_threads as VisualHullOptions).
OccupancyBricks PackOccupancy(const VoxelGrid& grid, int num_threads);

// The same bricks reading only the voxels of the index box [first, last]
// (inclusive), which must hold every occupied voxel (e.g. the box of a
// hull's surface voxels): the rest of the grid is not scanned. first > last
// on some axis: no occupied voxel, all bricks empty.
OccupancyBricks PackOccupancy(const VoxelGrid& grid, const Eigen::Vector3i& first,
                              const Eigen::Vector3i& last, int num_threads);

}  // namespace sfsat
