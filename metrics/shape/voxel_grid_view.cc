#include "metrics/shape/voxel_grid_view.h"

#include <limits>
#include <sstream>

namespace sfsat {

Status VoxelGridGeometry::Check() const {
  if (!origin_m.allFinite()) return Status::Error("voxel grid: origin_m is not finite");
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m)) {
    std::ostringstream msg;
    msg << "voxel grid: voxel_size_m must be positive and finite, got " << voxel_size_m;
    return Status::Error(msg.str());
  }
  if ((dims.array() < 1).any()) {
    std::ostringstream msg;
    msg << "voxel grid: dims must be at least 1 on every axis, got " << dims.transpose();
    return Status::Error(msg.str());
  }
  if (num_voxels() > std::numeric_limits<int32_t>::max()) {
    std::ostringstream msg;
    msg << "voxel grid: too many voxels (" << dims.transpose() << ")";
    return Status::Error(msg.str());
  }
  return Status::Ok();
}

bool VoxelGridGeometry::SameAs(const VoxelGridGeometry& other) const {
  return dims == other.dims && (origin_m - other.origin_m).cwiseAbs().maxCoeff() <= 1e-9 &&
         std::abs(voxel_size_m - other.voxel_size_m) <= 1e-9 * voxel_size_m;
}

Status VoxelGridView::Check() const {
  SFSAT_RETURN_IF_ERROR(geometry.Check());
  if (occupancy == nullptr) return Status::Error("voxel grid: occupancy is null");
  return Status::Ok();
}

int64_t VoxelGridView::CountOccupied() const {
  int64_t count = 0;
  const int64_t n = geometry.num_voxels();
  for (int64_t i = 0; i < n; ++i) count += occupancy[i] != 0;
  return count;
}

}  // namespace sfsat
