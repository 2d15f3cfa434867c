#include "core/skeleton/forward_kinematics.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "core/geometry/rigid3.h"
#include "core/skeleton/skeleton.h"

namespace sfsat {
namespace {

RigidArray<double> ToArray(const Rigid3d& r) {
  RigidArray<double> out;
  QuaternionToArray(r.rotation, out.q);
  for (int i = 0; i < 3; ++i) out.t[i] = r.translation[i];
  return out;
}

Rigid3d FromArray(const RigidArray<double>& a) {
  return Rigid3d(ArrayToQuaternion(a.q), Eigen::Vector3d(a.t[0], a.t[1], a.t[2]));
}

// A 4-joint chain with arbitrarily rotated rest frames.
Skeleton Chain() {
  std::vector<Joint> joints(4);
  const Eigen::Vector3d aas[4] = {
      {0.1, 0.2, 0.3}, {-0.5, 0.4, 0.9}, {1.2, -0.3, 0.2}, {0, 0.7, -1.1}};
  const Eigen::Vector3d ts[4] = {
      {0.1, 0.0, 1.0}, {0.0, 0.3, 0.1}, {0.25, 0.0, -0.05}, {0.0, -0.2, 0.3}};
  for (int i = 0; i < 4; ++i) {
    std::string name = std::to_string(i);  // not "j" + ...: a GCC 12 false -Wrestrict
    name.insert(name.begin(), 'j');
    joints[i].name = std::move(name);
    joints[i].parent = i - 1;
    joints[i].parent_from_joint_rest = Rigid3d(QuaternionFromAngleAxis(aas[i]), ts[i]);
  }
  return Skeleton(joints);
}

// FK with the templated chain links: world_from_joint of the last joint and the
// world position of a point fixed in it.
template <typename T>
void ChainFk(const Skeleton& s, const Eigen::Vector3d& root_t, const T* local_aa /* 3 per joint */,
             const double point_in_last[3], T out[3]) {
  RigidArray<T> world;
  for (int i = 0; i < s.num_joints(); ++i) {
    const RigidArray<T> link =
        ChainLink<T>(ToArray(s.joint(i).parent_from_joint_rest), local_aa + 3 * i);
    if (i == 0) {
      RigidArray<double> translation;
      translation.q[0] = 1;
      translation.q[1] = translation.q[2] = translation.q[3] = 0;
      for (int k = 0; k < 3; ++k) translation.t[k] = root_t[k];
      world = ComposeRigid(CastRigid<T>(translation), link);
    } else {
      world = ComposeRigid(world, link);
    }
  }
  const T p[3] = {T(point_in_last[0]), T(point_in_last[1]), T(point_in_last[2])};
  TransformPoint(world, p, out);
}

TEST(ForwardKinematicsTest, ChainLinksMatchSkeletonWorldFromJoint) {
  const Skeleton s = Chain();
  ASSERT_TRUE(s.Validate().ok());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  SkeletonPose pose = SkeletonPose::Rest(s.num_joints());
  pose.root_translation = Eigen::Vector3d(0.3, -0.2, 0.05);
  double aa[12];
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) aa[3 * i + k] = u(rng);
    pose.local_rotations[i] = QuaternionFromAngleAxis(Eigen::Vector3d(aa + 3 * i));
  }
  const std::vector<Rigid3d> world = s.WorldFromJoint(pose);
  const double point[3] = {0.05, 0.1, -0.02};
  double fk[3];
  ChainFk(s, pose.root_translation, aa, point, fk);
  const Eigen::Vector3d expected = world[3] * Eigen::Vector3d(point[0], point[1], point[2]);
  EXPECT_LT((Eigen::Vector3d(fk[0], fk[1], fk[2]) - expected).norm(), 1e-13);
}

TEST(ForwardKinematicsTest, ComposeInverseTransformMatchRigid3d) {
  const Rigid3d a(QuaternionFromAngleAxis(Eigen::Vector3d(0.3, 0.2, -1.0)),
                  Eigen::Vector3d(1, 2, 3));
  const Rigid3d b(QuaternionFromAngleAxis(Eigen::Vector3d(-2.0, 0.1, 0.4)),
                  Eigen::Vector3d(0, -1, 4));
  const Rigid3d ab = FromArray(ComposeRigid(ToArray(a), ToArray(b)));
  EXPECT_LT((ab.ToMatrix() - (a * b).ToMatrix()).norm(), 1e-13);
  const Rigid3d inv = FromArray(InverseRigid(ToArray(a)));
  EXPECT_LT((inv.ToMatrix() - a.Inverse().ToMatrix()).norm(), 1e-13);
  const double aa[3] = {0.4, -0.5, 0.6}, t[3] = {1, 2, 3};
  const Rigid3d r = FromArray(RigidFromAngleAxis(aa, t));
  EXPECT_LT(GeodesicAngleRad(r.rotation, QuaternionFromAngleAxis(Eigen::Vector3d(0.4, -0.5, 0.6))),
            1e-7);
  EXPECT_LT((r.translation - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
}

TEST(ForwardKinematicsTest, JetDerivativesMatchNumericDifferences) {
  constexpr int kParams = 12;
  using Jet = ceres::Jet<double, kParams>;
  const Skeleton s = Chain();
  const Eigen::Vector3d root_t(0.1, 0.2, 0.3);
  // Include identity local rotations (the tracker starts there).
  double aa[kParams] = {0.0, 0.0, 0.0, 0.4, -0.2, 0.1, -0.9, 0.3, 0.5, 0.0, 0.0, 0.0};
  Jet aa_jet[kParams];
  for (int i = 0; i < kParams; ++i) aa_jet[i] = Jet(aa[i], i);
  const double point[3] = {0.02, -0.07, 0.11};
  Jet out[3];
  ChainFk(s, root_t, aa_jet, point, out);
  double value[3];
  ChainFk(s, root_t, aa, point, value);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[k].a, value[k], 1e-14);
  const double h = 1e-6;
  for (int i = 0; i < kParams; ++i) {
    double plus[kParams], minus[kParams];
    std::copy(aa, aa + kParams, plus);
    std::copy(aa, aa + kParams, minus);
    plus[i] += h;
    minus[i] -= h;
    double op[3], om[3];
    ChainFk(s, root_t, plus, point, op);
    ChainFk(s, root_t, minus, point, om);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(out[k].v[i], (op[k] - om[k]) / (2 * h), 1e-7) << "param " << i << " coord " << k;
    }
  }
}

}  // namespace
}  // namespace sfsat
