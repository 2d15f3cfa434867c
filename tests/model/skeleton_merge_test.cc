// The merge rules on a constructed asymmetric skeleton with known answers.
#include "tracker/model/skeleton_merge.h"

#include <gtest/gtest.h>

namespace sfsat {
namespace {

SkeletonJoints AsymmetricSkeleton() {
  SkeletonJoints j;
  const auto ball = [](double x, double y, double z) {
    return SkeletonJoint{JointKind::kBall, Eigen::Vector3d(x, y, z), Eigen::Vector3d::UnitX()};
  };
  const auto hinge = [](double x, double y, double z, const Eigen::Vector3d& axis) {
    return SkeletonJoint{JointKind::kHinge, Eigen::Vector3d(x, y, z), axis};
  };
  // Left is -X. The left shoulder is 10 mm higher, the left hip 4 mm lower; the
  // left upper arm is 0.30 m long, the right 0.28 m; the thighs 0.43 and 0.41 m.
  j["left_shoulder"] = ball(-0.18, 0, 1.42);
  j["right_shoulder"] = ball(0.18, 0, 1.41);
  j["left_elbow"] = ball(-0.18, 0, 1.42 - 0.30);
  j["left_elbow"].kind = JointKind::kHinge;
  j["right_elbow"] = hinge(0.18, 0, 1.41 - 0.28, -Eigen::Vector3d::UnitX());
  j["left_hip"] = ball(-0.09, 0, 0.926);
  j["right_hip"] = ball(0.09, 0, 0.930);
  j["left_knee"] = hinge(-0.09, 0, 0.926 - 0.43, Eigen::Vector3d::UnitX());
  j["right_knee"] = hinge(0.09, 0, 0.930 - 0.41, Eigen::Vector3d::UnitX());
  return j;
}

TEST(BodyAxesOf, LeftFromTheRightToTheLeftJoints) {
  StatusOr<BodyAxes> axes = BodyAxesOf(AsymmetricSkeleton());
  ASSERT_TRUE(axes.ok()) << axes.message();
  EXPECT_LT((axes->left - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-9);
  EXPECT_LT((axes->up - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((axes->forward - Eigen::Vector3d(0, 1, 0)).norm(), 1e-9);
}

TEST(BodyAxesOf, NamesAMissingJoint) {
  SkeletonJoints joints = AsymmetricSkeleton();
  joints.erase("right_knee");
  StatusOr<BodyAxes> axes = BodyAxesOf(joints);
  ASSERT_FALSE(axes.ok());
  EXPECT_EQ(axes.message(), "skeleton: no right_knee joint");
}

TEST(BodyAxesOf, RefusesLeftAndRightOnTopOfEachOther) {
  SkeletonJoints joints = AsymmetricSkeleton();
  for (const char* role : {"left_shoulder", "right_shoulder", "left_hip", "right_hip"}) {
    joints[role].centre_m.x() = 0;
  }
  StatusOr<BodyAxes> axes = BodyAxesOf(joints);
  ASSERT_FALSE(axes.ok());
  EXPECT_NE(axes.message().find("do not give a left direction"), std::string::npos);
}

TEST(ApplySymmetryRules, EqualHeightsAndMeanLengths) {
  SkeletonJoints joints = AsymmetricSkeleton();
  const StatusOr<BodyAxes> axes = BodyAxesOf(joints);
  ASSERT_TRUE(axes.ok());
  StatusOr<SymmetryResiduals> r = ApplySymmetryRules(*axes, &joints);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_NEAR(r->shoulder_height_mm, 10.0, 1e-9);
  EXPECT_NEAR(r->hip_height_mm, -4.0, 1e-9);
  EXPECT_NEAR(r->upper_arm_length_m, 0.29, 1e-12);
  EXPECT_NEAR(r->thigh_length_m, 0.42, 1e-12);
  EXPECT_NEAR(joints["left_shoulder"].centre_m.z(), 1.415, 1e-12);
  EXPECT_NEAR(joints["right_shoulder"].centre_m.z(), 1.415, 1e-12);
  EXPECT_NEAR(joints["left_hip"].centre_m.z(), 0.928, 1e-12);
  EXPECT_NEAR(joints["right_hip"].centre_m.z(), 0.928, 1e-12);
  for (const char* side : {"left", "right"}) {
    const std::string s(side);
    const Eigen::Vector3d arm = joints[s + "_elbow"].centre_m - joints[s + "_shoulder"].centre_m;
    const Eigen::Vector3d thigh = joints[s + "_knee"].centre_m - joints[s + "_hip"].centre_m;
    EXPECT_NEAR(arm.norm(), 0.29, 1e-12) << side;
    EXPECT_NEAR(thigh.norm(), 0.42, 1e-12) << side;
    // The bones keep their directions (straight down here).
    EXPECT_NEAR(arm.normalized().z(), -1.0, 1e-9) << side;
  }
  // The arm length residual is measured after the heights are equal.
  EXPECT_NEAR(r->upper_arm_length_mm, (0.295 - 0.285) * 1e3, 1e-9);
  EXPECT_NEAR(r->thigh_length_mm, (0.432 - 0.408) * 1e3, 1e-9);
}

TEST(OrientHingeAxes, PointsEveryHingeToTheSubjectsRight) {
  SkeletonJoints joints = AsymmetricSkeleton();
  const StatusOr<BodyAxes> axes = BodyAxesOf(joints);
  ASSERT_TRUE(axes.ok());
  OrientHingeAxes(*axes, &joints);
  for (const char* role : {"left_elbow", "right_elbow", "left_knee", "right_knee"}) {
    EXPECT_LT(joints[role].axis.dot(axes->left), 0) << role;
  }
  EXPECT_EQ(joints["left_shoulder"].axis, Eigen::Vector3d::UnitX());  // balls untouched
}

}  // namespace
}  // namespace sfsat
