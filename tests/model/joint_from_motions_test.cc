#include "tracker/model/joint_from_motions.h"

#include <gtest/gtest.h>

#include <random>

#include "core/geometry/rotation.h"

namespace sfsat {
namespace {

// The motion that turns by angle_deg about axis through centre.
Rigid3d TurnAbout(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double angle_deg) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(DegToRad(angle_deg), axis.normalized()));
  return Rigid3d(q, centre - q * centre);
}

const Eigen::Vector3d kCentre(0.31, -0.05, 1.12);

// A limb hanging from the centre, along -z, as the locator sees it.
HingeLocator HangingLimb() {
  HingeLocator limb;
  limb.limb_centroid_m = kCentre + Eigen::Vector3d(0.0, 0.0, -0.15);
  limb.limb_direction = Eigen::Vector3d::UnitZ();
  return limb;
}

TEST(SolveJointFromMotions, RecoversABallJointExactly) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  std::vector<Rigid3d> motions;
  for (int j = 0; j < 12; ++j) {
    const Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
    motions.push_back(TurnAbout(kCentre, axis, 10.0 + 5.0 * j));
  }
  auto joint = SolveJointFromMotions(JointKind::kBall, motions, HingeLocator());
  ASSERT_TRUE(joint.ok()) << joint.message();
  EXPECT_LT((joint->centre_m - kCentre).norm(), 1e-9);
  EXPECT_EQ(joint->conditioning.rank, 3);
  EXPECT_NEAR(joint->conditioning.range_deg, 65.0, 1e-6);
  EXPECT_LT(joint->residual_rms_mm, 1e-6);
  EXPECT_TRUE(joint->conditioning.dropped.empty());
}

// A hinge's motions fix its axis line; the limb's long axis picks the point on it.
TEST(SolveJointFromMotions, RecoversAHingeAxisAndTheCentreWhereTheLimbMeetsIt) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.2, 0.0).normalized();
  std::vector<Rigid3d> motions;
  for (int j = 1; j <= 10; ++j) motions.push_back(TurnAbout(kCentre, axis, 12.0 * j));
  auto joint = SolveJointFromMotions(JointKind::kHinge, motions, HangingLimb());
  ASSERT_TRUE(joint.ok()) << joint.message();
  EXPECT_LT((joint->axis - axis).norm(), 1e-9);
  EXPECT_LT((joint->centre_m - kCentre).norm(), 1e-9);
  EXPECT_EQ(joint->conditioning.rank, 2);
}

// Limbs lost by their alignment in a third of the frames: the least-median
// start and the trimming drop exactly those frames.
TEST(SolveJointFromMotions, DropsFramesWhoseMotionsDisagree) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  std::vector<Rigid3d> motions;
  std::vector<int> lost;
  for (int j = 0; j < 30; ++j) {
    const Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
    Rigid3d m = TurnAbout(kCentre, axis, 20.0 + j);
    m.translation += 0.0005 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    if (j % 3 == 1) {
      m = TurnAbout(kCentre + Eigen::Vector3d(0.2, 0.1 * normal(rng), -0.3), axis, 60.0);
      lost.push_back(j);
    }
    motions.push_back(m);
  }
  auto joint = SolveJointFromMotions(JointKind::kBall, motions, HingeLocator());
  ASSERT_TRUE(joint.ok()) << joint.message();
  EXPECT_LT((joint->centre_m - kCentre).norm(), 0.002);
  EXPECT_EQ(joint->conditioning.dropped, lost);
  EXPECT_LT(joint->residual_rms_mm, 2.0);
}

TEST(SolveJointFromMotions, RefusesAPartThatDoesNotTurn) {
  std::vector<Rigid3d> motions(5, TurnAbout(kCentre, Eigen::Vector3d::UnitX(), 2.0));
  auto joint = SolveJointFromMotions(JointKind::kHinge, motions, HangingLimb());
  ASSERT_FALSE(joint.ok());
  EXPECT_EQ(joint.message(),
            "the moving part turns at most 2 deg relative to the base, 15 deg needed to locate "
            "the joint (does the exercise move the joint?)");
}

TEST(SolveJointFromMotions, RefusesABallJointThatTurnsAboutOneAxis) {
  std::vector<Rigid3d> motions;
  for (int j = 1; j <= 6; ++j)
    motions.push_back(TurnAbout(kCentre, Eigen::Vector3d::UnitY(), 15.0 * j));
  auto joint = SolveJointFromMotions(JointKind::kBall, motions, HingeLocator());
  ASSERT_FALSE(joint.ok());
  EXPECT_NE(joint.message().find("have rank 2"), std::string::npos) << joint.message();
  EXPECT_NE(joint.message().find("the part turns about one axis only"), std::string::npos);
}

TEST(SolveJointFromMotions, NeedsTwoFrames) {
  auto joint = SolveJointFromMotions(
      JointKind::kBall, {TurnAbout(kCentre, Eigen::Vector3d::UnitY(), 30.0)}, HingeLocator());
  ASSERT_FALSE(joint.ok());
  EXPECT_EQ(joint.message(), "a joint needs the motions of at least 2 frames, got 1");
}

TEST(LimbLine, FitsTheLongAxisOfAPointCloud) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 50; ++i) {
    const double t = 0.01 * i;
    points.push_back(kCentre + Eigen::Vector3d(0.3 * t, 0.0, -t) +
                     0.01 * Eigen::Vector3d(std::cos(i), std::sin(i), 0.0));
  }
  const HingeLocator line = LimbLine(points);
  EXPECT_GT(std::abs(line.limb_direction.dot(Eigen::Vector3d(0.3, 0.0, -1.0).normalized())), 0.999);
}

}  // namespace
}  // namespace sfsat
