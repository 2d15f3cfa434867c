#include "tracker/align/reverse_visibility.h"

#include <gtest/gtest.h>

#include "tests/testing/sfs_test_scene.h"
#include "tests/testing/turntable_object.h"
#include "tracker/sfs/hull_visibility.h"

namespace sfsat {
namespace {

// The camera moved by M sees X where the original camera sees M X.
TEST(MovedCameras, SeeThePointsWhereTheCamerasSeeThemMoved) {
  const CameraRig rig = testing::TestRing(160, 120, 22.0, 4);
  const Rigid3d m = testing::TurntableMotion(3, 17.0, Eigen::Vector2d(0.1, -0.05));
  const std::vector<Camera> moved = MovedCameras(rig.cameras, m);
  const Eigen::Vector3d x(0.05, 0.1, 1.05);
  for (size_t k = 0; k < moved.size(); ++k) {
    const auto a = moved[k].Project(x);
    const auto b = rig.cameras[k].Project(m * x);
    ASSERT_TRUE(a && b);
    EXPECT_NEAR((*a - *b).norm(), 0.0, 1e-9);
    EXPECT_NEAR((moved[k].CenterInWorld() - m.Inverse() * rig.cameras[k].CenterInWorld()).norm(),
                0.0, 1e-12);
  }
}

// The flags agree with a march of every test ray through the hull (the oracle),
// and each camera sees some but far from all of the surface points.
TEST(HullVisibilityFlags, AgreeWithTheVoxelMarch) {
  const testing::Scene scene = testing::TurntableObject();
  const CameraRig rig = testing::TestRing(160, 120, 22.0, 6);
  const testing::RenderedFrame frame = testing::Render(scene, rig);
  VisualHullOptions options;
  options.voxel_size_m = 0.01;
  auto hull = CarveVisualHull(testing::ViewsOf(frame), options);
  ASSERT_TRUE(hull.ok()) << hull.message();
  const std::vector<Eigen::Vector3d> points = scene.SurfaceSamples(500);
  const Rigid3d m = testing::TurntableMotion(1, 40.0, Eigen::Vector2d(0.02, 0.0));
  const std::vector<Camera> cameras = MovedCameras(rig.cameras, m);
  const auto flags =
      HullVisibilityFlags(*hull, PackOccupancy(hull->grid, 1), cameras, points, 2.0, 2);
  ASSERT_EQ(flags.size(), cameras.size());
  for (size_t k = 0; k < cameras.size(); ++k) {
    int visible = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      const auto uv = cameras[k].Project(points[i]);
      const bool expected =
          uv && cameras[k].InImage(*uv) &&
          VisibleThroughHull(hull->grid, points[i], cameras[k].CenterInWorld(), 2.0);
      ASSERT_EQ(flags[k][i] != 0, expected) << "camera " << k << " point " << i;
      visible += flags[k][i];
    }
    EXPECT_GT(visible, 0.1 * points.size());
    EXPECT_LT(visible, 0.6 * points.size());
  }
}

}  // namespace
}  // namespace sfsat
