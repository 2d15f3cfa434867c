#include "tracker/model/shape_surface.h"

#include <gtest/gtest.h>

#include "tests/testing/turntable_test_scene.h"
#include "tracker/model/hull_refinement.h"

namespace sfsat {
namespace {

// A textured sphere turned in front of 4 cameras: the refined hull's surface
// voxels get outward normals and the texture's colors.
TEST(ComputeShapeSurface, NormalsPointOutAndColorsFollowTheTexture) {
  const Eigen::Vector3d centre(0.0, 0.0, 1.0);
  const testing::Scene scene{{{centre, 0.25}}, {}};
  const CameraRig rig = testing::TestRing(200, 150, 22.0, 4);
  std::vector<Rigid3d> motions;
  for (int j = 0; j < 6; ++j) motions.push_back(testing::TurntableMotion(j, 60.0, {0.0, 0.0}));
  const TurntableInput input = testing::RenderTurntable(scene, rig, motions);
  std::vector<std::vector<cv::Mat>> masks;
  for (const TurntableFrameImages& f : input.frames) masks.push_back(f.masks);
  VisualHullOptions options;
  options.voxel_size_m = 0.005;
  auto hull = RefineVisualHull(rig, masks, motions, options);
  ASSERT_TRUE(hull.ok()) << hull.message();
  auto views = RefinementViews(rig, masks, motions);
  ASSERT_TRUE(views.ok());
  std::vector<ColorView> color_views;
  for (size_t v = 0; v < views->size(); ++v) {
    color_views.push_back({(*views)[v].camera, input.frames[v / 4].images_bgr[v % 4],
                           input.frames[v / 4].masks[v % 4]});
  }
  auto surface = ComputeShapeSurface(*hull, color_views, ShapeSurfaceOptions());
  ASSERT_TRUE(surface.ok()) << surface.message();
  ASSERT_EQ(surface->positions_m.size(), hull->surface_voxels.size());
  double color_error = 0;
  int colored = 0, outward = 0;
  double mean_cosine = 0;
  for (size_t i = 0; i < surface->positions_m.size(); ++i) {
    const Eigen::Vector3d radial = (surface->positions_m[i] - centre).normalized();
    outward += surface->normals[i].dot(radial) > 0.8 ? 1 : 0;
    mean_cosine += surface->normals[i].dot(radial);
    EXPECT_NEAR(surface->normals[i].norm(), 1.0, 1e-9);
    if (surface->num_views[i] == 0) continue;
    ++colored;
    // The texture at the nearest point of the sphere.
    const Eigen::Vector3f truth = testing::Scene::Texture(centre + 0.25 * radial);
    color_error += (surface->colors_rgb[i] - truth).norm();
  }
  const double n = static_cast<double>(surface->positions_m.size());
  // Staircase surfaces: normals within ~37 degrees of the radial direction.
  EXPECT_GT(outward, 0.98 * n);
  EXPECT_GT(mean_cosine / n, 0.95);
  // Cameras at 1.3 m see the sphere's top but not its bottom.
  EXPECT_GT(colored, 0.8 * n);
  EXPECT_EQ(surface->num_unseen, static_cast<int>(n) - colored);
  // The texture changes by ~0.2 per 5 mm: a voxel centre is not the surface point.
  EXPECT_LT(color_error / colored, 0.08);
}

TEST(SurfaceVoxelNormal, IsZeroForAnIsolatedVoxel) {
  VoxelGrid grid;
  grid.voxel_size_m = 0.01;
  grid.dims = Eigen::Vector3i(5, 5, 5);
  grid.occupancy.assign(125, 0);
  grid.occupancy[grid.Index(2, 2, 2)] = 1;
  EXPECT_EQ(SurfaceVoxelNormal(grid, Eigen::Vector3i(2, 2, 2), 2), Eigen::Vector3d::Zero());
  // A half space z <= 2: the normal of its top layer is +Z.
  for (int z = 0; z <= 2; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x) grid.occupancy[grid.Index(x, y, z)] = 1;
  EXPECT_NEAR(
      (SurfaceVoxelNormal(grid, Eigen::Vector3i(2, 2, 2), 2) - Eigen::Vector3d::UnitZ()).norm(),
      0.0, 1e-12);
}

TEST(ShapeSurfaceOptions, NamesTheBadField) {
  ShapeSurfaceOptions o;
  o.num_best_views = 0;
  EXPECT_EQ(o.Check().message(), "num_best_views: expected >= 1");
}

}  // namespace
}  // namespace sfsat
