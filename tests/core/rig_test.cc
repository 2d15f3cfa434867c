#include "core/camera/rig.h"

#include <gtest/gtest.h>

#include "core/geometry/rotation.h"

namespace sfsat {
namespace {

TEST(RigTest, RingCamerasSeeTheTargetAtTheImageCentre) {
  RingRigOptions options;
  options.num_cameras = 8;
  options.num_overhead_cameras = 2;
  options.width = 160;
  options.height = 120;
  ASSERT_TRUE(options.Check().ok()) << options.Check().message();
  const CameraRig rig = MakeRingRig(options);
  ASSERT_EQ(rig.size(), 10);
  for (const Camera& camera : rig.cameras) {
    const auto uv = camera.Project(options.target_in_world);
    ASSERT_TRUE(uv.has_value()) << camera.name;
    EXPECT_NEAR(uv->x(), 79.5, 1e-9) << camera.name;
    EXPECT_NEAR(uv->y(), 59.5, 1e-9) << camera.name;
    // Image up is world up: a point above the target appears straight above it.
    const auto above = camera.Project(options.target_in_world + Eigen::Vector3d(0, 0, 0.2));
    ASSERT_TRUE(above.has_value());
    EXPECT_LT(above->y(), uv->y() - 1.0) << camera.name;
    EXPECT_NEAR(above->x(), uv->x(), 1e-9) << camera.name;
    // Horizontal field of view.
    EXPECT_NEAR(2.0 * std::atan(0.5 * options.width / camera.intrinsics.fx),
                DegToRad(options.horizontal_fov_deg), 1e-12);
  }
}

TEST(RigTest, RingLayoutNamesAndAzimuths) {
  RingRigOptions options;
  options.num_cameras = 4;
  options.radius_m = 3.0;
  options.height_m = 1.5;
  options.num_overhead_cameras = 1;
  options.overhead_height_m = 3.2;
  options.overhead_radius_m = 0.5;
  const CameraRig rig = MakeRingRig(options);
  ASSERT_EQ(rig.size(), 5);
  EXPECT_EQ(rig.cameras[0].name, "cam00");
  EXPECT_EQ(rig.cameras[3].name, "cam03");
  EXPECT_EQ(rig.cameras[4].name, "top00");
  EXPECT_EQ(rig.FindCamera("cam02"), 2);
  EXPECT_EQ(rig.FindCamera("top00"), 4);
  EXPECT_EQ(rig.FindCamera("nope"), -1);
  // Camera 0 in front of the subject (+Y), then counter-clockwise seen from above.
  EXPECT_LT((rig.cameras[0].CenterInWorld() - Eigen::Vector3d(0, 3.0, 1.5)).norm(), 1e-12);
  EXPECT_LT((rig.cameras[1].CenterInWorld() - Eigen::Vector3d(-3.0, 0, 1.5)).norm(), 1e-12);
  EXPECT_LT((rig.cameras[2].CenterInWorld() - Eigen::Vector3d(0, -3.0, 1.5)).norm(), 1e-12);
  EXPECT_LT((rig.cameras[4].CenterInWorld() - Eigen::Vector3d(0, 0.5, 3.2)).norm(), 1e-12);
  // Facing the subject, its right side (+X) shows on the image's left.
  const auto right_side = rig.cameras[0].Project(Eigen::Vector3d(0.3, 0, 0.95));
  ASSERT_TRUE(right_side.has_value());
  EXPECT_LT(right_side->x(), rig.cameras[0].intrinsics.cx - 1.0);
  // From behind (camera 2), it shows on the right.
  const auto from_behind = rig.cameras[2].Project(Eigen::Vector3d(0.3, 0, 0.95));
  ASSERT_TRUE(from_behind.has_value());
  EXPECT_GT(from_behind->x(), rig.cameras[2].intrinsics.cx + 1.0);
}

TEST(RigTest, LookAtGivesARotationWithTheRightAxes) {
  const Eigen::Vector3d centre(1.0, -2.0, 1.7), target(0.2, 0.4, 0.9);
  const Rigid3d cam_from_world = LookAt(centre, target);
  const Eigen::Matrix3d r = cam_from_world.RotationMatrix();
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((cam_from_world * centre).norm(), 1e-12);
  const Eigen::Vector3d target_in_cam = cam_from_world * target;
  EXPECT_NEAR(target_in_cam.x(), 0, 1e-12);
  EXPECT_NEAR(target_in_cam.y(), 0, 1e-12);
  EXPECT_NEAR(target_in_cam.z(), (target - centre).norm(), 1e-12);
  // The camera x axis is horizontal (no roll).
  const Eigen::Vector3d x_in_world = cam_from_world.rotation.conjugate() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_in_world.z(), 0, 1e-12);
}

TEST(RigTest, LookAtStraightDownIsStillARotation) {
  const Rigid3d cam_from_world = LookAt(Eigen::Vector3d(0, 0, 4), Eigen::Vector3d(0, 0, 0));
  const Eigen::Matrix3d r = cam_from_world.RotationMatrix();
  ASSERT_TRUE(r.allFinite());
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT(((cam_from_world * Eigen::Vector3d::Zero()) - Eigen::Vector3d(0, 0, 4)).norm(), 1e-12);
}

TEST(RigTest, OptionsCheckNamesTheField) {
  RingRigOptions options;
  EXPECT_TRUE(options.Check().ok());
  options.radius_m = -1;
  EXPECT_NE(options.Check().message().find("radius_m"), std::string::npos);
  options = RingRigOptions();
  options.width = 0;
  EXPECT_NE(options.Check().message().find("width"), std::string::npos);
  options = RingRigOptions();
  options.horizontal_fov_deg = 180;
  EXPECT_NE(options.Check().message().find("horizontal_fov_deg"), std::string::npos);
  options = RingRigOptions();
  options.num_cameras = 0;
  EXPECT_FALSE(options.Check().ok());
  options.num_overhead_cameras = 1;
  options.overhead_height_m = 0.5;  // below the target
  EXPECT_NE(options.Check().message().find("overhead_height_m"), std::string::npos);
}

}  // namespace
}  // namespace sfsat
