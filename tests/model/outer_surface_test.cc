// The outer surface of a hull with a cavity: a solid cube with a hollow inside.
#include "tracker/model/outer_surface.h"

#include <gtest/gtest.h>

namespace sfsat {
namespace {

TEST(OuterSurfaceVoxels, LeavesOutTheWallsOfACavity) {
  VisualHull hull;
  VoxelGrid& g = hull.grid;
  g.voxel_size_m = 0.01;
  g.dims = Eigen::Vector3i(20, 20, 20);
  g.occupancy.assign(g.num_voxels(), 0);
  // The cube [4, 15]^3, hollow in [8, 11]^3.
  const auto in = [](int i, int lo, int hi) { return i >= lo && i <= hi; };
  for (int k = 0; k < 20; ++k) {
    for (int j = 0; j < 20; ++j) {
      for (int i = 0; i < 20; ++i) {
        const bool cube = in(i, 4, 15) && in(j, 4, 15) && in(k, 4, 15);
        const bool cavity = in(i, 8, 11) && in(j, 8, 11) && in(k, 8, 11);
        g.occupancy[g.Index(i, j, k)] = cube && !cavity;
      }
    }
  }
  int outer_expected = 0, cavity_walls = 0;
  for (int k = 0; k < 20; ++k) {
    for (int j = 0; j < 20; ++j) {
      for (int i = 0; i < 20; ++i) {
        if (!g.Occupied(i, j, k)) continue;
        const bool surface = !g.Occupied(i + 1, j, k) || !g.Occupied(i - 1, j, k) ||
                             !g.Occupied(i, j + 1, k) || !g.Occupied(i, j - 1, k) ||
                             !g.Occupied(i, j, k + 1) || !g.Occupied(i, j, k - 1);
        if (!surface) continue;
        hull.surface_voxels.emplace_back(i, j, k);
        const bool on_cube_face = i == 4 || i == 15 || j == 4 || j == 15 || k == 4 || k == 15;
        outer_expected += on_cube_face;
        cavity_walls += !on_cube_face;
      }
    }
  }
  ASSERT_GT(cavity_walls, 0);
  const std::vector<uint8_t> outer = OuterSurfaceVoxels(hull);
  ASSERT_EQ(outer.size(), hull.surface_voxels.size());
  int num_outer = 0;
  for (size_t s = 0; s < outer.size(); ++s) {
    const Eigen::Vector3i& v = hull.surface_voxels[s];
    const bool on_cube_face =
        v.x() == 4 || v.x() == 15 || v.y() == 4 || v.y() == 15 || v.z() == 4 || v.z() == 15;
    EXPECT_EQ(outer[s] != 0, on_cube_face) << v.transpose();
    num_outer += outer[s];
  }
  EXPECT_EQ(num_outer, outer_expected);
  EXPECT_EQ(num_outer, 12 * 12 * 12 - 10 * 10 * 10);
}

}  // namespace
}  // namespace sfsat
