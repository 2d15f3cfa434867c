#include "scenarios/motion/keyframe_script.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/geometry/rotation.h"
#include "core/skeleton/hinge_axis.h"
#include "core/skeleton/pose_builder.h"
#include "scenarios/util/yaml_fields.h"
#include "tests/testing/test_humanoid.h"

namespace sfsat {
namespace {

using ::testing::HasSubstr;
using testing::JointPositions;
using testing::MakeTestHumanoid;

KeyframeScript ParseOrDie(const std::string& text, const std::string& name = "test.yaml") {
  auto node = LoadYamlString(text, name);
  EXPECT_TRUE(node.ok()) << node.message();
  auto script = ParseKeyframeScript(*node, name);
  EXPECT_TRUE(script.ok()) << script.message();
  return *script;
}

Status ParseStatus(const std::string& text, const std::string& name = "bad.yaml") {
  auto node = LoadYamlString(text, name);
  if (!node.ok()) return node.status();
  return ParseKeyframeScript(*node, name).status();
}

double AngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return RadToDeg(GeodesicAngleRad(a, b));
}

TEST(KeyframeScriptTest, EulerIsIntrinsicXyz) {
  const Eigen::Quaterniond q = RotationFromEulerXyzDeg({30, 40, 50});
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(DegToRad(30), Eigen::Vector3d::UnitX()) *
                                      Eigen::AngleAxisd(DegToRad(40), Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(DegToRad(50), Eigen::Vector3d::UnitZ());
  EXPECT_LT(AngleDeg(q, expected), 1e-9);
  // +x swings a limb hanging along -z forward (+y).
  const Eigen::Vector3d down(0, 0, -1);
  EXPECT_TRUE(
      (RotationFromEulerXyzDeg({90, 0, 0}) * down).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  // +y swings it towards -x (the left side), -y towards +x (the right side).
  EXPECT_TRUE(
      (RotationFromEulerXyzDeg({0, 90, 0}) * down).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  // Axis-angle form.
  EXPECT_LT(AngleDeg(RotationFromAxisAngleDeg({2, 0, 0}, 90), RotationFromEulerXyzDeg({90, 0, 0})),
            1e-9);
}

// A script's rotation at an elbow or knee, given in its hinge frame, in world axes.
Eigen::Quaterniond HingeScriptRotation(const Skeleton& skeleton, int joint,
                                       const Eigen::Vector3d& xyz_deg) {
  const Eigen::Quaterniond frame = RestHingeFrame(skeleton, joint);
  return frame * RotationFromEulerXyzDeg(xyz_deg) * frame.conjugate();
}

TEST(KeyframeScriptTest, KeyframesAreHitExactlyAndEndsHold) {
  const KeyframeScript script = ParseOrDie(R"(
name: test
fps: 30
keyframes:
  - frame: 0
  - frame: 10
    rotations_deg: {left_elbow: [90, 0, 0], right_shoulder: {axis: [0, 0, 1], angle_deg: 40}}
    root_translation_m: [0.1, 0.2, -0.05]
  - frame: 25
    ease: in_out
    rotations_deg: {left_elbow: [20, 0, 0]}
    root_rotation_deg: [0, 0, 45]
)");
  const Skeleton skeleton = MakeTestHumanoid();
  auto frames = SampleKeyframeScriptInWorldAxes(script, skeleton, 40, 30.0);
  ASSERT_TRUE(frames.ok()) << frames.message();
  ASSERT_EQ(frames->size(), 40u);
  const int elbow = skeleton.FindRole("left_elbow");
  const int shoulder = skeleton.FindRole("right_shoulder");
  const auto at = [&](int f, int j) { return (*frames)[f].joint_delta_in_world_axes.at(j); };
  EXPECT_LT(AngleDeg(at(0, elbow), Eigen::Quaterniond::Identity()), 1e-9);
  EXPECT_LT(AngleDeg(at(10, elbow), HingeScriptRotation(skeleton, elbow, {90, 0, 0})), 1e-9);
  EXPECT_LT(AngleDeg(at(10, shoulder), RotationFromEulerXyzDeg({0, 0, 40})), 1e-9);
  EXPECT_TRUE((*frames)[10].root_translation_m.isApprox(Eigen::Vector3d(0.1, 0.2, -0.05), 1e-12));
  EXPECT_LT(AngleDeg(at(25, elbow), HingeScriptRotation(skeleton, elbow, {20, 0, 0})), 1e-9);
  // The shoulder was not mentioned at frame 25: it carries over.
  EXPECT_LT(AngleDeg(at(25, shoulder), RotationFromEulerXyzDeg({0, 0, 40})), 1e-9);
  EXPECT_LT(AngleDeg(at(25, 0), RotationFromEulerXyzDeg({0, 0, 45})), 1e-9);
  // After the last keyframe the pose holds.
  for (int f = 26; f < 40; ++f) {
    EXPECT_LT(AngleDeg(at(f, elbow), at(25, elbow)), 1e-9);
    EXPECT_TRUE((*frames)[f].root_translation_m.isApprox((*frames)[25].root_translation_m));
  }
  // In between: strictly between the keys (monotone for a single-axis move).
  const double mid = AngleDeg(at(5, elbow), Eigen::Quaterniond::Identity());
  EXPECT_GT(mid, 10.0);
  EXPECT_LT(mid, 80.0);
}

TEST(KeyframeScriptTest, TimesInSecondsAndSamplingFpsFrames) {
  // Keys given as frames without a script fps use the sampling fps.
  const KeyframeScript script = ParseOrDie(R"(
keyframes:
  - frame: 0
  - frame: 8
    rotations_deg: {left_knee: [-60, 0, 0]}
)");
  EXPECT_EQ(script.time_unit, KeyTimeUnit::kFrames);
  const Skeleton skeleton = MakeTestHumanoid();
  const int knee = skeleton.FindRole("left_knee");
  for (double fps : {10.0, 50.0}) {
    auto frames = SampleKeyframeScriptInWorldAxes(script, skeleton, 12, fps);
    ASSERT_TRUE(frames.ok());
    EXPECT_LT(AngleDeg((*frames)[8].joint_delta_in_world_axes.at(knee),
                       HingeScriptRotation(skeleton, knee, {-60, 0, 0})),
              1e-9);
  }
  const KeyframeScript seconds = ParseOrDie(R"(
keyframes:
  - time_s: 0.5
    rotations_deg: {left_knee: [-30, 0, 0]}
  - time_s: 1.0
    rotations_deg: {left_knee: [-60, 0, 0]}
)");
  auto frames = SampleKeyframeScriptInWorldAxes(seconds, skeleton, 30, 20.0);
  ASSERT_TRUE(frames.ok());
  // Before the first key the first pose holds; keys at t = 0.5 s (frame 10) and 1 s (20).
  EXPECT_LT(AngleDeg((*frames)[0].joint_delta_in_world_axes.at(knee),
                     HingeScriptRotation(skeleton, knee, {-30, 0, 0})),
            1e-9);
  EXPECT_LT(AngleDeg((*frames)[20].joint_delta_in_world_axes.at(knee),
                     HingeScriptRotation(skeleton, knee, {-60, 0, 0})),
            1e-9);
}

// Per-frame angular velocity (deg per frame, world frame) of the left shoulder.
std::vector<Eigen::Vector3d> ShoulderVelocities(const std::string& ease, int num_frames,
                                                double fps) {
  const KeyframeScript script = ParseOrDie("ease: " + ease + R"(
keyframes:
  - time_s: 0.0
  - time_s: 0.5
    rotations_deg: {left_shoulder: [40, 10, 0]}
  - time_s: 1.0
    rotations_deg: {left_shoulder: [80, 30, 10]}
  - time_s: 1.6
    rotations_deg: {left_shoulder: [100, 50, 20]}
  - time_s: 2.0
    rest: true
)");
  const Skeleton skeleton = MakeTestHumanoid();
  const int j = skeleton.FindRole("left_shoulder");
  auto frames = SampleKeyframeScriptInWorldAxes(script, skeleton, num_frames, fps);
  EXPECT_TRUE(frames.ok());
  std::vector<Eigen::Vector3d> velocity;
  for (int f = 1; f < num_frames; ++f) {
    const Eigen::Quaterniond a = (*frames)[f - 1].joint_delta_in_world_axes.at(j);
    const Eigen::Quaterniond b = (*frames)[f].joint_delta_in_world_axes.at(j);
    velocity.push_back(AngleAxisFromQuaternion(b * a.conjugate()) * (180.0 / kPi));
  }
  return velocity;
}

double MaxVelocityChange(const std::vector<Eigen::Vector3d>& velocity) {
  double max_change = 0;
  for (size_t i = 1; i < velocity.size(); ++i) {
    max_change = std::max(max_change, (velocity[i] - velocity[i - 1]).norm());
  }
  return max_change;
}

TEST(KeyframeScriptTest, SmoothInterpolationHasBoundedStepsAndContinuousVelocity) {
  const std::vector<Eigen::Vector3d> velocity = ShoulderVelocities("smooth", 201, 100.0);
  double max_step = 0;
  for (const Eigen::Vector3d& v : velocity) max_step = std::max(max_step, v.norm());
  // About 45 deg in 0.5 s = 0.9 deg/frame on average; the return to rest (about
  // 115 deg in 0.4 s, 2.9 deg/frame on average) peaks at 1.5x that.
  EXPECT_LT(max_step, 4.5);
  // C1: the velocity changes by no more than the curves' own acceleration (at most
  // 6 x 115 deg / 40^2 frames = 0.43 deg/frame^2), also across the keys; linear
  // interpolation, which is only C0, jumps by far more at the keys.
  EXPECT_LT(MaxVelocityChange(velocity), 0.5);
  EXPECT_GT(MaxVelocityChange(ShoulderVelocities("linear", 201, 100.0)), 1.0);
  // Velocity is non-zero through interior keys where the motion goes on (smooth
  // passes through) ...
  EXPECT_GT(velocity[49].norm(), 0.3);
  EXPECT_GT(velocity[99].norm(), 0.3);
  // ... and zero at the ends.
  EXPECT_LT(velocity.front().norm(), 0.05 * max_step);
  EXPECT_LT(velocity.back().norm(), 0.05 * max_step);
}

TEST(KeyframeScriptTest, EasesAndHolds) {
  const KeyframeScript script = ParseOrDie(R"(
fps: 10
keyframes:
  - frame: 0
  - frame: 10
    ease: linear
    rotations_deg: {right_knee: [-100, 0, 0]}
    hold_frames: 5
  - frame: 25
    ease: in_out
    rotations_deg: {right_knee: [0, 0, 0]}
)");
  const Skeleton skeleton = MakeTestHumanoid();
  const int j = skeleton.FindRole("right_knee");
  auto frames = SampleKeyframeScriptInWorldAxes(script, skeleton, 26, 10.0);
  ASSERT_TRUE(frames.ok());
  const auto angle = [&](int f) {
    return AngleDeg((*frames)[f].joint_delta_in_world_axes.at(j), Eigen::Quaterniond::Identity());
  };
  // Linear: equal steps of 10 deg.
  for (int f = 1; f <= 10; ++f) EXPECT_NEAR(angle(f) - angle(f - 1), 10.0, 1e-6) << f;
  // Hold from frame 10 to 15.
  for (int f = 10; f <= 15; ++f) EXPECT_NEAR(angle(f), 100.0, 1e-9) << f;
  // in_out: slow at both ends (smoothstep), symmetric about the middle.
  EXPECT_LT(100.0 - angle(16), 100.0 - angle(20) - 40.0);
  EXPECT_NEAR(angle(20), 50.0, 1e-6);
  EXPECT_NEAR(angle(25), 0.0, 1e-9);
}

TEST(KeyframeScriptTest, RestKeyframeResetsUnmentionedChannels) {
  const KeyframeScript script = ParseOrDie(R"(
keyframes:
  - time_s: 0
    rotations_deg: {left_hip: [30, 0, 0], right_hip: [20, 0, 0]}
    root_translation_m: [0, 0, -0.1]
  - time_s: 1
    rest: true
    rotations_deg: {left_hip: [10, 0, 0]}
)");
  const Skeleton skeleton = MakeTestHumanoid();
  auto frames = SampleKeyframeScriptInWorldAxes(script, skeleton, 11, 10.0);
  ASSERT_TRUE(frames.ok());
  const WorldAxesPose& last = frames->back();
  EXPECT_LT(AngleDeg(last.joint_delta_in_world_axes.at(skeleton.FindRole("left_hip")),
                     RotationFromEulerXyzDeg({10, 0, 0})),
            1e-9);
  EXPECT_LT(AngleDeg(last.joint_delta_in_world_axes.at(skeleton.FindRole("right_hip")),
                     Eigen::Quaterniond::Identity()),
            1e-9);
  EXPECT_LT(last.root_translation_m.norm(), 1e-12);
}

// The rotation convention table of docs/scenarios.md, checked on joint positions.
TEST(KeyframeScriptTest, ConventionTableOnTheHumanoid) {
  const Skeleton skeleton = MakeTestHumanoid();
  struct Case {
    const char* role;
    Eigen::Vector3d xyz_deg;
    const char* child_role;
    Eigen::Vector3d expected_direction;  // of the bone joint -> child after the rotation
  };
  const std::vector<Case> cases = {
      {"left_elbow", {90, 0, 0}, "left_wrist", {0, 1, 0}},  // elbow flexion: forward
      {"right_elbow", {90, 0, 0}, "right_wrist", {0, 1, 0}},
      {"left_shoulder", {90, 0, 0}, "left_elbow", {0, 1, 0}},  // arm raised forward
      {"right_shoulder", {90, 0, 0}, "right_elbow", {0, 1, 0}},
      {"left_shoulder", {0, 90, 0}, "left_elbow", {-1, 0, 0}},  // arm abducted (out)
      {"right_shoulder", {0, -90, 0}, "right_elbow", {1, 0, 0}},
      {"left_hip", {90, 0, 0}, "left_knee", {0, 1, 0}},  // kick forward
      {"right_hip", {90, 0, 0}, "right_knee", {0, 1, 0}},
      {"left_hip", {0, 45, 0}, "left_knee", {-1, 0, 0}},  // leg abducted
      {"right_hip", {0, -45, 0}, "right_knee", {1, 0, 0}},
      {"left_knee", {-90, 0, 0}, "left_ankle", {0, -1, 0}},  // knee flexion: back
      {"right_knee", {-90, 0, 0}, "right_ankle", {0, -1, 0}},
      {"spine", {-45, 0, 0}, "head", {0, 1, 0}},  // bend forward
      {"spine", {0, 45, 0}, "head", {1, 0, 0}},   // lean to the right
  };
  const std::vector<Eigen::Vector3d> rest =
      JointPositions(skeleton, SkeletonPose::Rest(skeleton.num_joints()));
  for (const Case& c : cases) {
    WorldAxesPose pose;
    pose.joint_delta_in_world_axes[skeleton.FindRole(c.role)] = RotationFromEulerXyzDeg(c.xyz_deg);
    const std::vector<Eigen::Vector3d> p =
        JointPositions(skeleton, PoseFromWorldAxesPose(skeleton, pose));
    const int child = skeleton.FindRole(c.child_role);
    const int joint = skeleton.FindRole(c.role);
    const Eigen::Vector3d bone = (p[child] - p[joint]).normalized();
    EXPECT_GT(bone.dot(c.expected_direction), 0.65)
        << c.role << " -> " << c.child_role << ": bone " << bone.transpose();
  }
  // Torso turns to its left (counter-clockwise from above) with +z.
  WorldAxesPose turn;
  turn.joint_delta_in_world_axes[skeleton.FindRole("chest")] = RotationFromEulerXyzDeg({0, 0, 30});
  const auto p = JointPositions(skeleton, PoseFromWorldAxesPose(skeleton, turn));
  const int ls = skeleton.FindRole("left_shoulder");
  EXPECT_LT(p[ls].y(), rest[ls].y() - 0.05);  // the left shoulder moves back
}

// Motions written in world-aligned rest axes drive skeletons with arbitrary joint
// frames identically (the A_i^T D_i A_i conversion).
TEST(KeyframeScriptTest, AvatarIndependentOfJointFrames) {
  const KeyframeScript script = ParseOrDie(R"(
keyframes:
  - time_s: 0
  - time_s: 0.4
    rotations_deg: {left_shoulder: [70, 30, 40], left_elbow: [90, 0, 0], right_hip: [40, -10, 5],
                    right_knee: [-70, 0, 0], chest: [-10, 5, 20]}
    root_rotation_deg: [0, 0, 30]
    root_translation_m: [0.1, 0.0, -0.02]
)");
  const Skeleton aligned = MakeTestHumanoid(0);
  const Skeleton rotated = MakeTestHumanoid(7);
  ASSERT_TRUE(rotated.Validate().ok());
  auto a = SampleKeyframeScript(script, aligned, 13, 30.0);
  auto b = SampleKeyframeScript(script, rotated, 13, 30.0);
  ASSERT_TRUE(a.ok() && b.ok());
  double max_diff = 0;
  for (int f = 0; f < 13; ++f) {
    const auto pa = JointPositions(aligned, (*a)[f]);
    const auto pb = JointPositions(rotated, (*b)[f]);
    for (size_t j = 0; j < pa.size(); ++j) max_diff = std::max(max_diff, (pa[j] - pb[j]).norm());
  }
  EXPECT_LT(max_diff, 1e-9);
  // And the world-axes rotations round-trip through the core inverse.
  const auto back = RoleRotationsFromPose(rotated, (*b)[12]);
  const int rotated_elbow = rotated.FindRole("left_elbow");
  EXPECT_LT(
      AngleDeg(back.at(rotated_elbow), HingeScriptRotation(rotated, rotated_elbow, {90, 0, 0})),
      1e-9);
}

TEST(KeyframeScriptTest, NamedJoints) {
  const KeyframeScript script = ParseOrDie(R"(
keyframes:
  - time_s: 0
    joints_deg: {jt_left_elbow: [45, 0, 0]}
)");
  const Skeleton skeleton = MakeTestHumanoid();
  auto frames = SampleKeyframeScriptInWorldAxes(script, skeleton, 2, 30);
  ASSERT_TRUE(frames.ok());
  const int elbow = skeleton.FindJoint("jt_left_elbow");
  EXPECT_LT(AngleDeg((*frames)[1].joint_delta_in_world_axes.at(elbow),
                     HingeScriptRotation(skeleton, elbow, {45, 0, 0})),
            1e-9);
  const KeyframeScript missing = ParseOrDie(R"(
keyframes:
  - time_s: 0
  - time_s: 1
    joints_deg: {mixamorig_LeftArm: [45, 0, 0]}
)",
                                            "missing.yaml");
  auto bad = SampleKeyframeScriptInWorldAxes(missing, skeleton, 2, 30);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.message(), HasSubstr("missing.yaml: keyframes[1].joints_deg.mixamorig_LeftArm"));
}

TEST(KeyframeScriptTest, HostileInputsNameFileKeyframeAndKey) {
  struct Case {
    const char* text;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"keyframes: [ {time_s: 0}, {time_s: 1, rotations_deg: {left_elbw: [1, 2, 3]}} ]",
       {"bad.yaml", "keyframes[1].rotations_deg.left_elbw", "unknown role 'left_elbw'"}},
      {"keyframes:\n  - time_s: 0\n  - time_s: 1\n  - time_s: 1\n",
       {"bad.yaml", "keyframes[2].time_s", "line 4", "strictly increase"}},
      {"keyframes:\n  - frame: 0\n    hold_frames: 10\n  - frame: 5\n",
       {"keyframes[1].frame", "hold", "strictly increase"}},
      {"keyframes:\n  - time_s: 0\n    rotations_deg: {left_knee: [1, 2]}\n",
       {"bad.yaml", "keyframes[0].rotations_deg.left_knee", "sequence of 3 numbers"}},
      {"keyframes:\n  - time_s: 0\n    root_translation_m: [0, 0, 0, 1]\n",
       {"keyframes[0].root_translation_m", "sequence of 3 numbers"}},
      {"keyframes:\n  - time_s: 0\n    ease: bouncy\n",
       {"keyframes[0].ease", "unknown ease 'bouncy'"}},
      {"keyframes:\n  - time_s: 0\n    tiem_s: 3\n", {"keyframes[0].tiem_s", "unknown key"}},
      {"keyframes:\n  - rotations_deg: {}\n", {"keyframes[0]", "time_s", "frame"}},
      {"keyframes:\n  - time_s: 0\n  - frame: 3\n", {"keyframes[1]", "mixes seconds"}},
      {"name: x\n", {"bad.yaml", "keyframes", "missing key"}},
      {"keyframes:\n  - time_s: abc\n", {"keyframes[0].time_s", "expected a number"}},
      {"keyframes:\n  - time_s: 0\n    rotations_deg: {left_knee: {axis: [0, 0, 0], angle_deg: "
       "3}}\n",
       {"keyframes[0].rotations_deg.left_knee.axis", "zero"}},
      {"keyframes: [ {time_s: 0}\n", {"bad.yaml", "malformed YAML", "line"}},
      {"keyframes:\n  - time_s: 0\n    rotations_deg:\n      left_knee: [10, 0, 0]\n"
       "      left_knee: [20, 0, 0]\n",
       {"bad.yaml: line 5: key 'left_knee' is given twice (first at line 4)"}},
      {"- just\n- a list\n", {"bad.yaml", "expected a map"}},
  };
  for (const Case& c : cases) {
    const Status s = ParseStatus(c.text);
    ASSERT_FALSE(s.ok()) << c.text;
    for (const std::string& e : c.expected) EXPECT_THAT(s.message(), HasSubstr(e)) << c.text;
  }
}

TEST(KeyframeScriptTest, ReadFromFileAndMissingFile) {
  const std::filesystem::path dir = std::filesystem::path(SFSAT_TEST_TMP_DIR) / "keyframe_script";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "wave.yaml").string();
  std::ofstream(path) << "name: wave\nkeyframes:\n  - time_s: 0\n  - time_s: 1\n"
                         "    rotations_deg: {right_shoulder: [0, -120, 0]}\n";
  auto script = ReadKeyframeScript(path);
  ASSERT_TRUE(script.ok()) << script.message();
  EXPECT_EQ(script->name, "wave");
  EXPECT_EQ(script->source_name, path);
  EXPECT_DOUBLE_EQ(script->EndTimeS(30), 1.0);
  const nlohmann::json j = KeyframeScriptToJson(*script);
  EXPECT_NEAR(j["keyframes"][1]["rotations"]["right_shoulder"]["angle_deg"].get<double>(), 120.0,
              1e-9);
  auto missing = ReadKeyframeScript((dir / "nope.yaml").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.message(), HasSubstr("nope.yaml: cannot open file"));
  // A role the skeleton lacks is reported at sampling.
  Skeleton tiny({Joint{"root", -1, Rigid3d(), "pelvis"}});
  auto s = SampleKeyframeScript(*script, tiny, 3, 30);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("keyframes[1].rotations_deg.right_shoulder"));
  EXPECT_THAT(s.message(), HasSubstr("not mapped"));
}

}  // namespace
}  // namespace sfsat
