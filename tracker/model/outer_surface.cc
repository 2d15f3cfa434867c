#include "tracker/model/outer_surface.h"

#include <Eigen/Core>

namespace sfsat {

std::vector<uint8_t> OuterSurfaceVoxels(const VisualHull& hull) {
  const VoxelGrid& g = hull.grid;
  const Eigen::Vector3i steps[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  // Empty voxels reached from the border.
  std::vector<uint8_t> outside(g.occupancy.size(), 0);
  std::vector<Eigen::Vector3i> stack;
  const auto push = [&](const Eigen::Vector3i& v) {
    if (!g.InBounds(v.x(), v.y(), v.z())) return;
    const int64_t index = g.Index(v.x(), v.y(), v.z());
    if (outside[index] || g.occupancy[index]) return;
    outside[index] = 1;
    stack.push_back(v);
  };
  for (int k = 0; k < g.dims.z(); ++k) {
    for (int j = 0; j < g.dims.y(); ++j) {
      for (int i = 0; i < g.dims.x(); ++i) {
        const bool border = i == 0 || j == 0 || k == 0 || i == g.dims.x() - 1 ||
                            j == g.dims.y() - 1 || k == g.dims.z() - 1;
        if (border) push(Eigen::Vector3i(i, j, k));
      }
    }
  }
  while (!stack.empty()) {
    const Eigen::Vector3i v = stack.back();
    stack.pop_back();
    for (const Eigen::Vector3i& step : steps) push(v + step);
  }
  std::vector<uint8_t> outer(hull.surface_voxels.size(), 0);
  for (size_t s = 0; s < hull.surface_voxels.size(); ++s) {
    const Eigen::Vector3i& v = hull.surface_voxels[s];
    for (const Eigen::Vector3i& step : steps) {
      const Eigen::Vector3i n = v + step;
      if (!g.InBounds(n.x(), n.y(), n.z()) || outside[g.Index(n.x(), n.y(), n.z())]) {
        outer[s] = 1;
        break;
      }
    }
  }
  return outer;
}

}  // namespace sfsat
