#include "tracker/sfs/hull_visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sfsat {

namespace {

// The 3D DDA of SegmentHitsOccupiedVoxel, reading occupancy through
// occupied(x, y, z) (voxels within the grid).
template <typename IsOccupied>
bool MarchSegment(const VoxelGrid& grid, const Eigen::Vector3d& from_in_world,
                  const Eigen::Vector3d& to_in_world, const IsOccupied& occupied) {
  if (grid.num_voxels() == 0) return false;
  // Voxel coordinates: voxel i covers q in [i, i + 1).
  const double inv_size = 1.0 / grid.voxel_size_m;
  const Eigen::Vector3d qa =
      (from_in_world - grid.origin_in_world) * inv_size + Eigen::Vector3d::Constant(0.5);
  const Eigen::Vector3d qb =
      (to_in_world - grid.origin_in_world) * inv_size + Eigen::Vector3d::Constant(0.5);
  const int dims[3] = {grid.dims.x(), grid.dims.y(), grid.dims.z()};
  // A segment that starts in an occupied voxel hits it first (the march below
  // would test it first too); hidden points mostly stop here. Within the grid
  // the coordinates are >= 0, so truncation is the floor.
  if (qa.x() >= 0 && qa.y() >= 0 && qa.z() >= 0 && qa.x() < dims[0] && qa.y() < dims[1] &&
      qa.z() < dims[2] && occupied(int(qa.x()), int(qa.y()), int(qa.z()))) {
    return true;
  }
  const Eigen::Vector3d d = qb - qa;
  double inv_d[3];
  double s0 = 0, s1 = 1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (qa[a] < 0 || qa[a] >= dims[a]) return false;
      inv_d[a] = 0;
      continue;
    }
    inv_d[a] = 1.0 / d[a];
    double ta = (0 - qa[a]) * inv_d[a], tb = (dims[a] - qa[a]) * inv_d[a];
    if (ta > tb) std::swap(ta, tb);
    s0 = std::max(s0, ta);
    s1 = std::min(s1, tb);
  }
  if (!(s1 > s0)) return false;
  int v[3], step[3];
  double t_max[3], t_delta[3];
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double q = qa[a] + s0 * d[a];
    v[a] = std::clamp(FloorToInt(q), 0, dims[a] - 1);  // |q| <= the grid size (clipped)
    if (d[a] > 0 && inv_d[a] != 0) {
      step[a] = 1;
      t_delta[a] = inv_d[a];
      t_max[a] = s0 + (v[a] + 1 - q) * inv_d[a];
    } else if (d[a] < 0 && inv_d[a] != 0) {
      step[a] = -1;
      t_delta[a] = -inv_d[a];
      t_max[a] = s0 + (v[a] - q) * inv_d[a];
    } else {
      step[a] = 0;
      t_delta[a] = kInf;
      t_max[a] = kInf;
    }
  }
  while (true) {
    if (occupied(v[0], v[1], v[2])) return true;
    const int a =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[a] > s1) return false;
    v[a] += step[a];
    if (v[a] < 0 || v[a] >= dims[a]) return false;
    t_max[a] += t_delta[a];
  }
}

}  // namespace

bool SegmentHitsOccupiedVoxel(const VoxelGrid& grid, const Eigen::Vector3d& from_in_world,
                              const Eigen::Vector3d& to_in_world) {
  const uint8_t* occ = grid.occupancy.data();
  const int64_t nx = grid.dims.x(), nxy = nx * grid.dims.y();
  return MarchSegment(grid, from_in_world, to_in_world, [occ, nx, nxy](int x, int y, int z) {
    return occ[x + nx * y + nxy * z] != 0;
  });
}

bool SegmentHitsOccupiedVoxel(const VoxelGrid& grid, const OccupancyBricks& bricks,
                              const Eigen::Vector3d& from_in_world,
                              const Eigen::Vector3d& to_in_world) {
  return MarchSegment(grid, from_in_world, to_in_world,
                      [&bricks](int x, int y, int z) { return bricks.Occupied(x, y, z); });
}

bool VisibleThroughHull(const VoxelGrid& grid, const Eigen::Vector3d& p_in_world,
                        const Eigen::Vector3d& camera_centre_in_world, double start_offset_voxels) {
  const Eigen::Vector3d to_camera = camera_centre_in_world - p_in_world;
  const double distance = to_camera.norm();
  const double offset = start_offset_voxels * grid.voxel_size_m;
  if (distance <= offset) return true;
  const Eigen::Vector3d start = p_in_world + to_camera * (offset / distance);
  return !SegmentHitsOccupiedVoxel(grid, start, camera_centre_in_world);
}

}  // namespace sfsat
