#include "core/skeleton/pose_builder.h"

#include <gtest/gtest.h>

#include <random>

#include "core/geometry/rotation.h"

namespace sfsat {
namespace {

Eigen::Quaterniond RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(*rng), n(*rng), n(*rng), n(*rng)).normalized();
}

// A branching skeleton whose rest frames are rotated arbitrarily.
Skeleton TwistedSkeleton(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const int parents[] = {-1, 0, 1, 2, 1, 4, 0, 6};
  const char* roles[] = {"pelvis",         "chest",       "left_shoulder", "left_elbow",
                         "right_shoulder", "right_elbow", "left_hip",      "left_knee"};
  std::vector<Joint> joints;
  for (int i = 0; i < 8; ++i) {
    Joint j;
    j.name = "joint" + std::to_string(i);
    j.parent = parents[i];
    j.role = roles[i];
    j.parent_from_joint_rest =
        Rigid3d(RandomRotation(&rng), Eigen::Vector3d(u(rng), u(rng), u(rng)));
    joints.push_back(j);
  }
  return Skeleton(joints);
}

TEST(PoseBuilderTest, WorldRotationChangeIsParentChangeTimesDelta) {
  const Skeleton s = TwistedSkeleton(3);
  ASSERT_TRUE(s.Validate().ok());
  std::mt19937 rng(9);
  std::map<int, Eigen::Quaterniond> deltas;
  for (int i : {0, 1, 3, 4, 7}) deltas[i] = RandomRotation(&rng);
  const Eigen::Vector3d root_t(0.2, -0.1, 0.05);
  const SkeletonPose pose = PoseFromRoleRotations(s, deltas, root_t);
  const std::vector<Rigid3d> rest = s.WorldFromJointRest();
  const std::vector<Rigid3d> posed = s.WorldFromJoint(pose);
  std::vector<Eigen::Quaterniond> change(s.num_joints());
  for (int i = 0; i < s.num_joints(); ++i) {
    change[i] = posed[i].rotation * rest[i].rotation.conjugate();
    const Eigen::Quaterniond delta = deltas.count(i) ? deltas[i] : Eigen::Quaterniond::Identity();
    const Eigen::Quaterniond expected =
        s.joint(i).parent < 0 ? delta : change[s.joint(i).parent] * delta;
    EXPECT_LT(GeodesicAngleRad(change[i], expected), 1e-9) << "joint " << i;
  }
  // The root rotates about the root joint, which moves only by the translation.
  EXPECT_LT((posed[0].translation - rest[0].translation - root_t).norm(), 1e-12);
  // A joint without a delta is carried rigidly by its parent.
  const Eigen::Vector3d offset_rest = rest[2].translation - rest[1].translation;
  const Eigen::Vector3d offset_posed = posed[2].translation - posed[1].translation;
  EXPECT_LT((offset_posed - change[1] * offset_rest).norm(), 1e-12);
}

TEST(PoseBuilderTest, SameDeltasGiveTheSameMotionOnDifferentSkeletons) {
  // Two skeletons with identical joint positions but different rest frame
  // orientations move their joints identically under the same deltas.
  Skeleton a = TwistedSkeleton(3);
  Skeleton b = a;
  std::mt19937 rng(21);
  const std::vector<Rigid3d> rest_a = a.WorldFromJointRest();
  std::vector<Rigid3d> world_b(a.num_joints());
  for (int i = 0; i < a.num_joints(); ++i) {
    world_b[i] = Rigid3d(RandomRotation(&rng), rest_a[i].translation);
  }
  for (int i = 0; i < b.num_joints(); ++i) {
    const int p = b.joint(i).parent;
    b.mutable_joints()[i].parent_from_joint_rest =
        p < 0 ? world_b[i] : world_b[p].Inverse() * world_b[i];
  }
  std::map<int, Eigen::Quaterniond> deltas = {
      {0, RandomRotation(&rng)}, {2, RandomRotation(&rng)}, {6, RandomRotation(&rng)}};
  const auto posed_a =
      a.WorldFromJoint(PoseFromRoleRotations(a, deltas, Eigen::Vector3d(0, 0, 0.1)));
  const auto posed_b =
      b.WorldFromJoint(PoseFromRoleRotations(b, deltas, Eigen::Vector3d(0, 0, 0.1)));
  for (int i = 0; i < a.num_joints(); ++i) {
    EXPECT_LT((posed_a[i].translation - posed_b[i].translation).norm(), 1e-12) << i;
  }
}

TEST(PoseBuilderTest, RoleRotationsFromPoseIsTheInverse) {
  const Skeleton s = TwistedSkeleton(5);
  std::mt19937 rng(2);
  std::map<int, Eigen::Quaterniond> deltas;
  for (int i = 0; i < s.num_joints(); ++i) deltas[i] = RandomRotation(&rng);
  const SkeletonPose pose = PoseFromRoleRotations(s, deltas, Eigen::Vector3d::Zero());
  const std::map<int, Eigen::Quaterniond> back = RoleRotationsFromPose(s, pose);
  ASSERT_EQ(back.size(), deltas.size());
  for (const auto& [i, q] : deltas) EXPECT_LT(GeodesicAngleRad(back.at(i), q), 1e-9) << i;
  // Rest pose: all identity.
  for (const auto& [i, q] : RoleRotationsFromPose(s, SkeletonPose::Rest(s.num_joints()))) {
    EXPECT_LT(GeodesicAngleRad(q, Eigen::Quaterniond::Identity()), 1e-12) << i;
  }
}

TEST(PoseBuilderTest, ByRoleName) {
  const Skeleton s = TwistedSkeleton(3);
  const Eigen::Quaterniond q = QuaternionFromAngleAxis(Eigen::Vector3d(0, 0.5, 0));
  auto pose = PoseFromRoleNameRotations(s, {{"left_elbow", q}}, Eigen::Vector3d::Zero());
  ASSERT_TRUE(pose.ok()) << pose.message();
  const SkeletonPose by_index = PoseFromRoleRotations(s, {{3, q}}, Eigen::Vector3d::Zero());
  EXPECT_LT(GeodesicAngleRad(pose->local_rotations[3], by_index.local_rotations[3]), 1e-12);
  auto bad = PoseFromRoleNameRotations(s, {{"right_knee", q}}, Eigen::Vector3d::Zero());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("role 'right_knee'"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace sfsat
