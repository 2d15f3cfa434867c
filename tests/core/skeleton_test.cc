#include "core/skeleton/skeleton.h"

#include <gtest/gtest.h>

#include <set>

#include "core/geometry/rotation.h"
#include "core/skeleton/body_model.h"

namespace sfsat {
namespace {

Joint MakeJoint(const std::string& name, int parent, const std::string& role,
                const Eigen::Vector3d& t, const Eigen::Vector3d& aa = Eigen::Vector3d::Zero()) {
  Joint j;
  j.name = name;
  j.parent = parent;
  j.role = role;
  j.parent_from_joint_rest = Rigid3d(QuaternionFromAngleAxis(aa), t);
  return j;
}

// A small humanoid: root (no role) -> pelvis -> ... with an extra unroled hand joint.
Skeleton Humanoid() {
  std::vector<Joint> j;
  j.push_back(MakeJoint("root", -1, "", {0, 0, 0}));
  j.push_back(MakeJoint("hips", 0, "pelvis", {0, 0, 0.95}));
  j.push_back(MakeJoint("chest", 1, "chest", {0, 0, 0.3}));
  j.push_back(MakeJoint("l_shoulder", 2, "left_shoulder", {-0.2, 0, 0.2}, {0, 0.3, 0}));
  j.push_back(MakeJoint("l_elbow", 3, "left_elbow", {-0.28, 0, 0}));
  j.push_back(MakeJoint("l_wrist", 4, "left_wrist", {-0.25, 0, 0}));
  j.push_back(MakeJoint("l_hand_tip", 5, "", {-0.08, 0, 0}));
  j.push_back(MakeJoint("r_hip", 1, "right_hip", {0.1, 0, -0.05}));
  j.push_back(MakeJoint("r_knee", 7, "right_knee", {0, 0, -0.42}));
  j.push_back(MakeJoint("head", 2, "head", {0, 0, 0.3}));
  return Skeleton(j);
}

TEST(SkeletonTest, ValidateAcceptsAGoodSkeleton) {
  EXPECT_TRUE(Humanoid().Validate().ok()) << Humanoid().Validate().message();
}

TEST(SkeletonTest, ValidateNamesTheProblem) {
  Skeleton s = Humanoid();
  s.mutable_joints()[4].parent = 6;  // child before parent
  EXPECT_NE(s.Validate().message().find("parents-first"), std::string::npos)
      << s.Validate().message();
  s = Humanoid();
  s.mutable_joints()[5].name = "l_elbow";
  EXPECT_NE(s.Validate().message().find("duplicate name"), std::string::npos);
  s = Humanoid();
  s.mutable_joints()[6].role = "left_wrist";
  EXPECT_NE(s.Validate().message().find("role 'left_wrist' is used by another joint"),
            std::string::npos);
  s = Humanoid();
  s.mutable_joints()[6].role = "left_pinky";
  EXPECT_NE(s.Validate().message().find("unknown role 'left_pinky'"), std::string::npos);
  s = Humanoid();
  s.mutable_joints()[0].parent = 0;
  EXPECT_FALSE(s.Validate().ok());
  EXPECT_FALSE(Skeleton().Validate().ok());
}

TEST(SkeletonTest, FindAndChildren) {
  const Skeleton s = Humanoid();
  EXPECT_EQ(s.FindJoint("l_elbow"), 4);
  EXPECT_EQ(s.FindJoint("missing"), -1);
  EXPECT_EQ(s.FindRole("right_knee"), 8);
  EXPECT_EQ(s.FindRole("left_knee"), -1);
  EXPECT_EQ(s.FindRole(""), -1);
  EXPECT_EQ(s.Children(1), (std::vector<int>{2, 7}));
  EXPECT_EQ(s.Children(2), (std::vector<int>{3, 9}));
  EXPECT_TRUE(s.Children(6).empty());
}

TEST(SkeletonTest, WorldFromJointFollowsTheConvention) {
  const Skeleton s = Humanoid();
  SkeletonPose pose = SkeletonPose::Rest(s.num_joints());
  pose.root_translation = Eigen::Vector3d(0.5, -0.25, 0.1);
  for (int i = 0; i < s.num_joints(); ++i) {
    pose.local_rotations[i] = QuaternionFromAngleAxis(Eigen::Vector3d(0.1 * i, -0.05 * i, 0.2));
  }
  const std::vector<Rigid3d> world = s.WorldFromJoint(pose);
  ASSERT_EQ(world.size(), 10u);
  // Brute force: compose along the ancestor path, root first.
  for (int i = 0; i < s.num_joints(); ++i) {
    std::vector<int> path;
    for (int k = i; k >= 0; k = s.joint(k).parent) path.insert(path.begin(), k);
    Rigid3d expected = Rigid3d::FromTranslation(pose.root_translation);
    for (int k : path) {
      expected = expected * s.joint(k).parent_from_joint_rest *
                 Rigid3d::FromRotation(pose.local_rotations[k]);
    }
    EXPECT_LT((world[i].ToMatrix() - expected.ToMatrix()).norm(), 1e-12) << i;
  }
  // Rest pose: the elbow sits at the summed offsets (no rest rotations on the path
  // except the shoulder's, which rotates the elbow's offset).
  const std::vector<Rigid3d> rest = s.WorldFromJointRest();
  const Eigen::Vector3d shoulder(-0.2, 0, 1.45);
  EXPECT_LT((rest[3].translation - shoulder).norm(), 1e-12);
  const Eigen::Vector3d elbow =
      shoulder + QuaternionFromAngleAxis(Eigen::Vector3d(0, 0.3, 0)) * Eigen::Vector3d(-0.28, 0, 0);
  EXPECT_LT((rest[4].translation - elbow).norm(), 1e-12);
}

TEST(BodyModelTest, RolesAndParts) {
  EXPECT_TRUE(IsCanonicalRole("left_elbow"));
  EXPECT_TRUE(IsCanonicalRole("pelvis"));
  EXPECT_FALSE(IsCanonicalRole("left_pinky"));
  EXPECT_FALSE(IsCanonicalRole(""));
  EXPECT_EQ(CanonicalRoles().size(), 21u);
  std::set<std::string> names;
  for (int p = 0; p < kNumBodyParts; ++p) {
    const PartInfo& info = PartTable()[p];
    EXPECT_EQ(static_cast<int>(info.part), p + 1);
    EXPECT_EQ(&GetPartInfo(info.part), &info);
    EXPECT_EQ(PartName(info.part), info.name);
    names.insert(info.name);
    if (info.part == BodyPart::kTorso) {
      EXPECT_EQ(info.parent, BodyPart::kBackground);
      continue;
    }
    EXPECT_TRUE(IsCanonicalRole(info.root_role)) << info.root_role;
    EXPECT_TRUE(IsCanonicalRole(info.end_role)) << info.end_role;
    EXPECT_LT(static_cast<int>(info.parent), static_cast<int>(info.part));  // parents first
  }
  EXPECT_EQ(names.size(), 9u);
  EXPECT_EQ(PartName(BodyPart::kBackground), "background");
  EXPECT_EQ(GetPartInfo(BodyPart::kLeftLowerArm).parent, BodyPart::kLeftUpperArm);
  EXPECT_STREQ(GetPartInfo(BodyPart::kRightShin).root_role, "right_knee");
  EXPECT_STREQ(GetPartInfo(BodyPart::kRightShin).end_role, "right_ankle");
}

TEST(BodyModelTest, TrackerJointsFollowThePaper) {
  int dof = 6;  // torso
  for (const TrackerJointInfo& j : TrackerJointTable()) {
    dof += j.dof;
    EXPECT_STREQ(GetPartInfo(j.child).root_role, j.role);
    const std::string role = j.role;
    const bool hinge =
        role.find("elbow") != std::string::npos || role.find("knee") != std::string::npos;
    EXPECT_EQ(j.dof, hinge ? 1 : 3) << role;
  }
  EXPECT_EQ(dof, 22);
  EXPECT_STREQ(TrackerJointTable()[0].role, "left_shoulder");
  EXPECT_EQ(TrackerJointTable()[5].child, BodyPart::kLeftShin);
}

TEST(BodyModelTest, JointPartsUseTheNearestPartStartingAncestor) {
  const std::vector<BodyPart> parts = JointParts(Humanoid());
  const std::vector<BodyPart> expected = {BodyPart::kTorso,        BodyPart::kTorso,
                                          BodyPart::kTorso,        BodyPart::kLeftUpperArm,
                                          BodyPart::kLeftLowerArm, BodyPart::kLeftLowerArm,
                                          BodyPart::kLeftLowerArm, BodyPart::kRightThigh,
                                          BodyPart::kRightShin,    BodyPart::kTorso};
  EXPECT_EQ(parts, expected);
}

}  // namespace
}  // namespace sfsat
