#include "scenarios/protocol/modeling_protocol.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/geometry/rotation.h"
#include "core/skeleton/hinge_axis.h"
#include "tests/testing/test_humanoid.h"

namespace sfsat {
namespace {

using ::testing::HasSubstr;
using testing::JointPositions;
using testing::MakeTestHumanoid;

double AngleDeg(const Eigen::Quaterniond& q) {
  return RadToDeg(GeodesicAngleRad(q, Eigen::Quaterniond::Identity()));
}

Eigen::Quaterniond Delta(const WorldAxesPose& p, int joint) {
  auto it = p.joint_delta_in_world_axes.find(joint);
  return it == p.joint_delta_in_world_axes.end() ? Eigen::Quaterniond::Identity() : it->second;
}

std::vector<WorldAxesPose> Generate(const ProtocolMotionSpec& spec, const Skeleton& skeleton) {
  auto frames = GenerateProtocolMotionInWorldAxes(spec, skeleton);
  EXPECT_TRUE(frames.ok()) << frames.message();
  return frames.ok() ? *frames : std::vector<WorldAxesPose>{};
}

class ExerciseTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ExerciseTest, OnlyTheExercisedJointMoves) {
  const std::string exercise = GetParam();
  const Skeleton skeleton = MakeTestHumanoid();
  ProtocolMotionSpec spec;
  spec.exercise = exercise;
  spec.num_frames = 40;
  const std::vector<WorldAxesPose> frames = Generate(spec, skeleton);
  ASSERT_EQ(frames.size(), 40u);
  const std::string role = exercise.substr(std::string("calib_").size());
  const std::string side = role.substr(0, role.find('_'));
  const int moving = skeleton.FindRole(role);
  const bool knee = role.find("knee") != std::string::npos;
  const int held_hip = knee ? skeleton.FindRole(side + "_hip") : -1;
  double max_angle = 0;
  for (const WorldAxesPose& p : frames) {
    EXPECT_LT(p.root_translation_m.norm(), 1e-12);
    for (int j = 0; j < skeleton.num_joints(); ++j) {
      const double a = AngleDeg(Delta(p, j));
      if (j == moving) {
        max_angle = std::max(max_angle, a);
      } else if (j == held_hip) {
        // The knee exercise holds the hip flexed (documented), constant over time.
        EXPECT_NEAR(a, spec.knee_hip_flexion_deg, 1e-6);
      } else {
        EXPECT_LT(a, 1e-9) << exercise << ": joint " << skeleton.joint(j).role << " moved";
      }
    }
  }
  // Wide range: shoulders >= 70 deg, elbows >= 110, hips >= 55, knees >= 105.
  const double wanted = role.find("shoulder") != std::string::npos ? 70
                        : role.find("elbow") != std::string::npos  ? 110
                        : role.find("hip") != std::string::npos    ? 55
                                                                   : 105;
  EXPECT_GE(max_angle, wanted) << exercise;
  // The first and last frames are at the reference placement (straight limb).
  EXPECT_LT(AngleDeg(Delta(frames.front(), moving)), 1e-9);
  EXPECT_LT(AngleDeg(Delta(frames.back(), moving)), 1e-9);
}

TEST_P(ExerciseTest, HingesBendOneWayAndFeetStayAboveTheFloor) {
  const Skeleton skeleton = MakeTestHumanoid();
  ProtocolMotionSpec spec;
  spec.exercise = GetParam();
  auto poses = GenerateProtocolMotion(spec, skeleton);
  ASSERT_TRUE(poses.ok()) << poses.message();
  auto world = Generate(spec, skeleton);
  const auto rest = JointPositions(skeleton, SkeletonPose::Rest(skeleton.num_joints()));
  for (size_t f = 0; f < poses->size(); ++f) {
    const auto p = JointPositions(skeleton, (*poses)[f]);
    for (const char* foot : {"left_ankle", "right_ankle", "left_toe", "right_toe"}) {
      const int j = skeleton.FindRole(foot);
      // Only the hip moves in the hip exercises: the toes dip about 1 cm as a straight
      // leg starts to swing back, as they would for a person.
      EXPECT_GT(p[j].z(), rest[j].z() - 0.015) << spec.exercise << " frame " << f << " " << foot;
    }
    for (const char* hinge : {"left_elbow", "right_elbow", "left_knee", "right_knee"}) {
      const int j = skeleton.FindRole(hinge);
      const Eigen::Quaterniond frame = RestHingeFrame(skeleton, j);
      const Eigen::Vector3d aa =
          AngleAxisFromQuaternion(frame.conjugate() * Delta(world[f], j) * frame);
      // Only about the hinge axis (x of the hinge frame); elbows flex with +x, knees with -x.
      EXPECT_LT(std::hypot(aa.y(), aa.z()), 1e-9) << hinge;
      const double sign = std::string(hinge).find("elbow") != std::string::npos ? 1.0 : -1.0;
      EXPECT_GE(sign * aa.x(), -1e-9) << spec.exercise << " " << hinge << " frame " << f;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllExercises, ExerciseTest,
                         ::testing::Values("calib_left_shoulder", "calib_right_shoulder",
                                           "calib_left_elbow", "calib_right_elbow",
                                           "calib_left_hip", "calib_right_hip", "calib_left_knee",
                                           "calib_right_knee"));

// The waist exercise turns only the spine joint: forward, to both sides and about
// the spine, starting and ending upright.
TEST(ModelingProtocolTest, WaistTurnsOnlyTheSpineThroughSeveralDirections) {
  const Skeleton skeleton = MakeTestHumanoid();
  ProtocolMotionSpec spec;
  spec.exercise = "calib_waist";
  const auto frames = Generate(spec, skeleton);
  ASSERT_EQ(frames.size(), 40u);
  const int spine = skeleton.FindRole("spine");
  ASSERT_GE(spine, 0);
  double forward = 0, left = 0, right = 0, twist = 0;
  for (const WorldAxesPose& p : frames) {
    for (int j = 0; j < skeleton.num_joints(); ++j) {
      if (j != spine) EXPECT_LT(AngleDeg(Delta(p, j)), 1e-9) << skeleton.joint(j).role << " moved";
    }
    const Eigen::Vector3d aa = AngleAxisFromQuaternion(Delta(p, spine)) * 180.0 / M_PI;
    forward = std::max(forward, aa.x());
    left = std::max(left, aa.y());
    right = std::max(right, -aa.y());
    twist = std::max(twist, std::abs(aa.z()));
  }
  EXPECT_GT(forward, 30.0);
  EXPECT_GT(left, 20.0);
  EXPECT_GT(right, 20.0);
  EXPECT_GT(twist, 30.0);
  EXPECT_LT(AngleDeg(Delta(frames.front(), spine)), 1e-9);
  EXPECT_LT(AngleDeg(Delta(frames.back(), spine)), 1e-9);
}

TEST(ModelingProtocolTest, ShoulderSweepsSeveralDirectionsAndSidesMirror) {
  const Skeleton skeleton = MakeTestHumanoid();
  const auto rest = JointPositions(skeleton, SkeletonPose::Rest(skeleton.num_joints()));
  for (const char* side : {"left", "right"}) {
    ProtocolMotionSpec spec;
    spec.exercise = std::string("calib_") + side + "_shoulder";
    auto poses = GenerateProtocolMotion(spec, skeleton);
    ASSERT_TRUE(poses.ok());
    const int shoulder = skeleton.FindRole(std::string(side) + "_shoulder");
    const int elbow = skeleton.FindRole(std::string(side) + "_elbow");
    const double outward = std::string(side) == "left" ? -1.0 : 1.0;
    double max_forward = -1, max_out = -1, max_back = -1;
    for (const SkeletonPose& pose : *poses) {
      const auto p = JointPositions(skeleton, pose);
      const Eigen::Vector3d bone = (p[elbow] - p[shoulder]).normalized();
      max_forward = std::max(max_forward, bone.y());
      max_back = std::max(max_back, -bone.y());
      max_out = std::max(max_out, outward * bone.x());
    }
    // From the 30 deg A-pose: forward raise to horizontal (30 deg out), sideways beyond
    // horizontal, back by >= 30 deg.
    EXPECT_GT(max_forward, 0.85) << side;
    EXPECT_GT(max_out, 0.95) << side;
    EXPECT_GT(max_back, 0.5) << side;
  }
}

TEST(ModelingProtocolTest, ElbowAndKneeContainStraightAndDeeplyBentFrames) {
  const Skeleton skeleton = MakeTestHumanoid();
  for (const char* exercise : {"calib_left_elbow", "calib_right_knee"}) {
    ProtocolMotionSpec spec;
    spec.exercise = exercise;
    const std::string role = std::string(exercise).substr(6);
    const auto frames = Generate(spec, skeleton);
    int straight = 0;
    double max_bend = 0;
    for (const WorldAxesPose& p : frames) {
      const double a = AngleDeg(Delta(p, skeleton.FindRole(role)));
      straight += a < 0.5;
      max_bend = std::max(max_bend, a);
    }
    EXPECT_GE(straight, 2) << exercise;
    EXPECT_GE(max_bend, 110) << exercise;
  }
}

TEST(ModelingProtocolTest, SwayIsSmallSmoothSeededAndRigid) {
  const Skeleton skeleton = MakeTestHumanoid();
  ProtocolMotionSpec spec;
  spec.exercise = "calib_left_elbow";
  spec.sway_deg = 1.0;
  spec.seed = 5;
  const auto a = Generate(spec, skeleton);
  const auto b = Generate(spec, skeleton);
  spec.seed = 6;
  const auto c = Generate(spec, skeleton);
  ASSERT_EQ(a.size(), 40u);
  double max_sway = 0, max_step = 0, diff_seed = 0;
  for (size_t f = 0; f < a.size(); ++f) {
    const Eigen::Quaterniond root = Delta(a[f], 0);
    max_sway = std::max(max_sway, AngleDeg(root));
    if (f > 0) max_step = std::max(max_step, RadToDeg(GeodesicAngleRad(Delta(a[f - 1], 0), root)));
    EXPECT_LT(RadToDeg(GeodesicAngleRad(root, Delta(b[f], 0))), 1e-12);  // deterministic
    diff_seed = std::max(diff_seed, RadToDeg(GeodesicAngleRad(root, Delta(c[f], 0))));
    // Other joints are untouched by the sway.
    EXPECT_LT(AngleDeg(Delta(a[f], skeleton.FindRole("right_elbow"))), 1e-12);
  }
  EXPECT_LT(AngleDeg(Delta(a[0], 0)), 1e-12);  // starts at the reference pose
  EXPECT_GT(max_sway, 0.5);
  EXPECT_LT(max_sway, 1.0 + 1e-9);
  EXPECT_LT(max_step, 0.5);
  EXPECT_GT(diff_seed, 0.05);
  // Rigid sway about the ground point below the root: that point stays fixed, so the
  // feet barely slide.
  auto poses = GenerateProtocolMotion(spec, skeleton);
  ASSERT_TRUE(poses.ok());
  const auto rest = JointPositions(skeleton, SkeletonPose::Rest(skeleton.num_joints()));
  for (const SkeletonPose& pose : *poses) {
    const auto p = JointPositions(skeleton, pose);
    const int ankle = skeleton.FindRole("left_ankle");
    EXPECT_LT((p[ankle] - rest[ankle]).norm(), 0.005);
  }
}

TEST(ModelingProtocolTest, TurntableTurnsAboutOneRevolutionAboutAnOffsetAxis) {
  const Skeleton skeleton = MakeTestHumanoid();
  ProtocolMotionSpec spec;
  spec.exercise = "turntable";
  spec.num_frames = 30;
  const auto frames = Generate(spec, skeleton);
  ASSERT_EQ(frames.size(), 30u);
  auto poses = GenerateProtocolMotion(spec, skeleton);
  ASSERT_TRUE(poses.ok());
  double total_deg = 0;
  for (size_t f = 1; f < frames.size(); ++f) {
    const Eigen::Quaterniond step = Delta(frames[f], 0) * Delta(frames[f - 1], 0).conjugate();
    const Eigen::Vector3d aa = AngleAxisFromQuaternion(step);
    EXPECT_NEAR(RadToDeg(aa.z()), 11.7, 1e-9);  // about +z, counter-clockwise from above
    EXPECT_LT(std::hypot(aa.x(), aa.y()), 1e-12);
    EXPECT_GT(std::abs(RadToDeg(aa.norm()) - 12.0), 0.2);  // not exactly 12 deg per frame
    total_deg += RadToDeg(aa.norm());
    for (int j = 1; j < skeleton.num_joints(); ++j) EXPECT_LT(AngleDeg(Delta(frames[f], j)), 1e-12);
  }
  // 30 frames span about one revolution (29 steps + the missing closing step).
  EXPECT_GT(total_deg + 11.7, 330.0);
  EXPECT_LT(total_deg + 11.7, 370.0);
  // The vertical rotation axis: the fixed point of the horizontal motion between two
  // frames, recovered from the root's motion, lies 4 cm from the root.
  const auto p0 = JointPositions(skeleton, (*poses)[0]);
  const auto p7 = JointPositions(skeleton, (*poses)[7]);
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(DegToRad(7 * 11.7)).toRotationMatrix();
  // p7 = c + R (p0 - c)  =>  (I - R) c = p7 - R p0
  const Eigen::Vector2d root0 = p0[0].head<2>(), root7 = p7[0].head<2>();
  const Eigen::Vector2d centre = (Eigen::Matrix2d::Identity() - r).inverse() * (root7 - r * root0);
  EXPECT_NEAR((centre - root0).norm(), 0.04, 1e-9);
  // Every joint keeps its height: a still subject on a flat turntable.
  for (size_t j = 0; j < p0.size(); ++j) EXPECT_NEAR(p0[j].z(), p7[j].z(), 1e-12);
  // Frame 0 is the reference pose.
  const auto rest = JointPositions(skeleton, SkeletonPose::Rest(skeleton.num_joints()));
  for (size_t j = 0; j < p0.size(); ++j) EXPECT_LT((p0[j] - rest[j]).norm(), 1e-12);
}

TEST(ModelingProtocolTest, ReferenceAbductionAppliesToEverySequence) {
  const Skeleton skeleton = MakeTestHumanoid();
  ProtocolMotionSpec spec;
  spec.exercise = "turntable";
  spec.arm_abduction_deg = 15;
  const auto frames = Generate(spec, skeleton);
  EXPECT_NEAR(AngleDeg(Delta(frames[0], skeleton.FindRole("left_shoulder"))), 15, 1e-9);
  const auto p = JointPositions(skeleton, PoseFromWorldAxesPose(skeleton, frames[0]));
  const auto rest = JointPositions(skeleton, SkeletonPose::Rest(skeleton.num_joints()));
  const int le = skeleton.FindRole("left_elbow"), re = skeleton.FindRole("right_elbow");
  EXPECT_LT(p[le].x(), rest[le].x() - 0.03);  // both arms further out
  EXPECT_GT(p[re].x(), rest[re].x() + 0.03);
}

TEST(ModelingProtocolTest, BadSpecsNameTheField) {
  const Skeleton skeleton = MakeTestHumanoid();
  ProtocolMotionSpec spec;
  spec.exercise = "calib_left_wrist";
  auto r = GenerateProtocolMotion(spec, skeleton);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("unknown exercise 'calib_left_wrist'"));
  spec.exercise = "turntable";
  spec.deg_per_frame = 0;
  EXPECT_THAT(spec.Check().message(), HasSubstr("deg_per_frame"));
  spec.deg_per_frame = 11.7;
  spec.num_frames = 1;
  EXPECT_THAT(spec.Check().message(), HasSubstr("num_frames"));
  spec.num_frames = 30;
  spec.sway_deg = -1;
  EXPECT_THAT(spec.Check().message(), HasSubstr("sway_deg"));
  EXPECT_FALSE(ProtocolExerciseScript(ProtocolMotionSpec{"turntable"}).ok());
}

}  // namespace
}  // namespace sfsat
