// ProjectOntoHinge (scenarios/bvh/hinge_projection.h) on limbs with known answers.
#include "scenarios/bvh/hinge_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/geometry/rotation.h"

namespace sfsat {
namespace {

Eigen::Quaterniond About(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(deg), axis.normalized()));
}

Eigen::Quaterniond RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(*rng), n(*rng), n(*rng), n(*rng)).normalized();
}

// A limb hanging down with its hinge axis perpendicular to it (an anatomical
// elbow), and one whose axis is world x with the arm 30 deg out (60 deg from it).
struct Limb {
  Eigen::Vector3d u0, f0, a;
};
const Limb kPerpendicular{-Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                          Eigen::Vector3d::UnitX()};
const Limb kTilted{Eigen::Vector3d(std::sin(DegToRad(30)), 0, -std::cos(DegToRad(30))),
                   Eigen::Vector3d(std::sin(DegToRad(30)), 0, -std::cos(DegToRad(30))),
                   Eigen::Vector3d::UnitX()};

TEST(HingeProjectionTest, AnExactHingeComesBackAsItIs) {
  std::mt19937 rng(7);
  for (const Limb& limb : {kPerpendicular, kTilted}) {
    for (const double flex : {30.0, 70.0, 110.0}) {
      const Eigen::Quaterniond upper = RandomRotation(&rng);
      const Eigen::Quaterniond lower = upper * About(limb.a, flex);
      const HingeProjection p = ProjectOntoHinge(upper, lower, limb.u0, limb.f0, limb.a, +1);
      EXPECT_NEAR(RadToDeg(p.flexion_rad), flex, 1e-6);
      EXPECT_NEAR(p.upper_twist_rad, 0.0, 1e-9);
      EXPECT_NEAR(p.residual_rad, 0.0, 1e-9);
      EXPECT_NEAR(p.direction_error_rad, 0.0, 1e-9);
      EXPECT_NEAR(p.upper.angularDistance(upper), 0.0, 1e-9);
    }
  }
}

TEST(HingeProjectionTest, ForearmTwistIsDroppedAndMeasured) {
  std::mt19937 rng(8);
  for (const Limb& limb : {kPerpendicular, kTilted}) {
    const Eigen::Quaterniond upper = RandomRotation(&rng);
    const Eigen::Quaterniond lower = upper * About(limb.a, 80.0) * About(limb.f0, 35.0);
    const HingeProjection p = ProjectOntoHinge(upper, lower, limb.u0, limb.f0, limb.a, +1);
    EXPECT_NEAR(RadToDeg(p.flexion_rad), 80.0, 1e-6);
    EXPECT_NEAR(RadToDeg(p.residual_rad), 35.0, 1e-6);
    EXPECT_NEAR(p.upper_twist_rad, 0.0, 1e-9);
    // Both bones still point where the given ones do.
    EXPECT_NEAR(((p.lower * limb.f0) - (lower * limb.f0)).norm(), 0.0, 1e-9);
    EXPECT_NEAR(((p.upper * limb.u0) - (upper * limb.u0)).norm(), 0.0, 1e-9);
  }
}

// A source elbow whose axis is turned about the upper arm by 25 deg: the upper arm
// takes that twist, the hinge the flexion, and the forearm points where it did.
TEST(HingeProjectionTest, AnotherHingeAxisBecomesUpperArmTwist) {
  const Limb& limb = kPerpendicular;
  const Eigen::Quaterniond upper = About(Eigen::Vector3d(1, 2, 0.5), 40.0);
  const Eigen::Vector3d source_axis = About(limb.u0, 25.0) * limb.a;
  const Eigen::Quaterniond lower = upper * About(source_axis, 60.0);
  const HingeProjection p = ProjectOntoHinge(upper, lower, limb.u0, limb.f0, limb.a, +1);
  EXPECT_NEAR(std::abs(RadToDeg(p.upper_twist_rad)), 25.0, 1e-6);
  EXPECT_NEAR(RadToDeg(p.flexion_rad), 60.0, 1e-6);
  EXPECT_NEAR(p.direction_error_rad, 0.0, 1e-9);
  EXPECT_NEAR(((p.lower * limb.f0) - (lower * limb.f0)).norm(), 0.0, 1e-9);
  // The upper arm's bone does not move; the hinge axis turned with it is the source's.
  EXPECT_NEAR(((p.upper * limb.u0) - (upper * limb.u0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(((p.upper * limb.a) - (upper * source_axis)).norm(), 0.0, 1e-9);
}

// On the tilted limb the forearm direction of a flexion is also reached by a
// hyperextension with the upper arm turned: the hinge's sign decides.
TEST(HingeProjectionTest, FlexionSignPicksTheAnatomicalSolution) {
  const Limb& limb = kTilted;
  const Eigen::Quaterniond upper = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond lower = About(limb.a, 70.0);
  for (const int sign : {+1, -1}) {
    const HingeProjection p = ProjectOntoHinge(upper, lower, limb.u0, limb.f0, limb.a, sign);
    EXPECT_NEAR(p.direction_error_rad, 0.0, 1e-9);
    EXPECT_GT(sign * p.flexion_rad, 0.0) << sign;
  }
}

// Near a straight limb the twist fades out: no jump as the bend passes through 0.
TEST(HingeProjectionTest, NearlyStraightLimbsChangeSmoothly) {
  const Limb& limb = kPerpendicular;
  const Eigen::Vector3d other_axis = About(limb.u0, 60.0) * limb.a;
  Eigen::Quaterniond previous;
  for (int k = 0; k <= 40; ++k) {
    const double bend = -10.0 + 0.5 * k;  // through straight
    const HingeProjection p = ProjectOntoHinge(Eigen::Quaterniond::Identity(),
                                               About(other_axis, bend), limb.u0, limb.f0, limb.a);
    if (k > 0) EXPECT_LT(RadToDeg(p.upper.angularDistance(previous)), 6.0) << bend;
    EXPECT_LT(RadToDeg(p.direction_error_rad), std::abs(bend) + 1e-6) << bend;
    previous = p.upper;
  }
}

}  // namespace
}  // namespace sfsat
