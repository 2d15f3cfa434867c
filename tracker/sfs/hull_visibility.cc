#include "tracker/sfs/hull_visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sfsat {

bool SegmentHitsOccupiedVoxel(const VoxelGrid& grid, const Eigen::Vector3d& from_in_world,
                              const Eigen::Vector3d& to_in_world) {
  if (grid.num_voxels() == 0) return false;
  // Voxel coordinates: voxel i covers q in [i, i + 1).
  const Eigen::Vector3d qa =
      (from_in_world - grid.origin_in_world) / grid.voxel_size_m + Eigen::Vector3d::Constant(0.5);
  const Eigen::Vector3d qb =
      (to_in_world - grid.origin_in_world) / grid.voxel_size_m + Eigen::Vector3d::Constant(0.5);
  {
    // A segment that starts in an occupied voxel hits it first (the march below
    // would test it first too); hidden points mostly stop here.
    const double x = std::floor(qa.x()), y = std::floor(qa.y()), z = std::floor(qa.z());
    if (x >= 0 && y >= 0 && z >= 0 && x < grid.dims.x() && y < grid.dims.y() && z < grid.dims.z() &&
        grid.occupancy[grid.Index(int(x), int(y), int(z))]) {
      return true;
    }
  }
  const Eigen::Vector3d d = qb - qa;
  double s0 = 0, s1 = 1;
  for (int a = 0; a < 3; ++a) {
    const double lo = 0, hi = grid.dims[a];
    if (std::abs(d[a]) < 1e-15) {
      if (qa[a] < lo || qa[a] >= hi) return false;
      continue;
    }
    double ta = (lo - qa[a]) / d[a], tb = (hi - qa[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    s0 = std::max(s0, ta);
    s1 = std::min(s1, tb);
  }
  if (!(s1 > s0)) return false;
  const Eigen::Vector3d q = qa + s0 * d;
  int v[3], step[3];
  double t_max[3], t_delta[3];
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    v[a] = std::clamp(static_cast<int>(std::floor(q[a])), 0, grid.dims[a] - 1);
    if (d[a] > 0) {
      step[a] = 1;
      t_delta[a] = 1.0 / d[a];
      t_max[a] = s0 + (v[a] + 1 - q[a]) / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      t_delta[a] = -1.0 / d[a];
      t_max[a] = s0 + (v[a] - q[a]) / d[a];
    } else {
      step[a] = 0;
      t_delta[a] = kInf;
      t_max[a] = kInf;
    }
  }
  const int nx = grid.dims.x();
  const int64_t nxy = int64_t(nx) * grid.dims.y();
  const uint8_t* occ = grid.occupancy.data();
  while (true) {
    if (occ[v[0] + nx * int64_t(v[1]) + nxy * v[2]]) return true;
    const int a =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[a] > s1) return false;
    v[a] += step[a];
    if (v[a] < 0 || v[a] >= grid.dims[a]) return false;
    t_max[a] += t_delta[a];
  }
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
