// The CMU walk (scenarios/library/walk_cmu.yaml: trial 131_01, start, walk,
// stop, at 30 fps) on the default procedural avatar, skinned on the CPU, no
// rendering: the mesh stands on the floor, no limb flips or twists, and the
// avatar walks the way the clip's subject faces. bvh_retarget_test.cc checks
// the retargeting itself on a joint-only humanoid; this checks what is rendered.
//
// The clip stands, kneels down on the left knee and gets up (source frames
// ~290-500 of 994 at 120 fps, the same window as bvh_retarget_test.cc), walks
// about 2.5 m along +Y and stops; it raises the right knee to hip height twice
// (output frames ~35-50 and ~180-190). "Upright" frames are those outside the
// kneel.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/geometry/rotation.h"
#include "core/io/bvh.h"
#include "core/skeleton/hinge_axis.h"
#include "renderer/avatar/procedural_avatar.h"
#include "renderer/avatar/skinning.h"
#include "scenarios/scenario/scenario.h"

namespace sfsat {
namespace {

std::string CmuPath() {
  return std::string(SFSAT_SHARED_DATA_DIR) + "/mocap/cmu_131_01_start_walk_stop.bvh";
}

// Horizontal unit facing of a subject from its left and right hip joints,
// (left - right) x up: +Y for the avatar at rest (left side at -X).
Eigen::Vector2d Facing(const Eigen::Vector3d& left, const Eigen::Vector3d& right) {
  return (left - right).cross(Eigen::Vector3d::UnitZ()).head<2>().normalized();
}

// Signed angle from a to b about +Z, radians.
double SignedAngle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
}

// Volume enclosed by a closed mesh with outward (counter-clockwise) triangles.
double EnclosedVolume(const AvatarMesh& mesh, const std::vector<Eigen::Vector3f>& positions) {
  double six_volume = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = positions[t[0]].cast<double>();
    const Eigen::Vector3d b = positions[t[1]].cast<double>();
    const Eigen::Vector3d c = positions[t[2]].cast<double>();
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

struct FrameStats {
  double lowest_vertex_z = 0.0;  // metres
  double volume_m3 = 0.0;
  bool upright = false;  // outside the kneel
  std::vector<Rigid3d> world_from_joint;
};

class CmuWalkOnDefaultAvatarTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(std::filesystem::exists(CmuPath()))
        << "third-party test data missing: " << CmuPath();
    StatusOr<std::string> path = ResolveScenario("walk_cmu");
    ASSERT_TRUE(path.ok()) << path.message();
    StatusOr<ScenarioSpec> spec = ReadScenario(*path);
    ASSERT_TRUE(spec.ok()) << spec.message();
    spec->motion.path = CmuPath();  // the test's data folder, whatever ${SHARED_DATA} says
    StatusOr<Avatar> avatar = MakeProceduralAvatar(ProceduralAvatarParams());
    ASSERT_TRUE(avatar.ok()) << avatar.message();
    StatusOr<std::vector<SkeletonPose>> poses = GenerateMotion(*spec, avatar->skeleton);
    ASSERT_TRUE(poses.ok()) << poses.message();
    StatusOr<BvhMotion> bvh = ReadBvh(CmuPath());
    ASSERT_TRUE(bvh.ok()) << bvh.message();

    avatar_ = new Avatar(*avatar);
    spec_ = new ScenarioSpec(*spec);
    bvh_ = new BvhMotion(*bvh);
    frames_ = new std::vector<FrameStats>;
    const Skeleton& skeleton = avatar_->skeleton;
    std::vector<Eigen::Vector3f> positions, normals;
    SkinMesh(avatar_->mesh, SkinMatrices(skeleton, SkeletonPose::Rest(skeleton.num_joints())),
             &positions, &normals);
    rest_volume_m3_ = EnclosedVolume(avatar_->mesh, positions);
    for (int f = 0; f < static_cast<int>(poses->size()); ++f) {
      const SkeletonPose& pose = (*poses)[f];
      FrameStats s;
      SkinMesh(avatar_->mesh, SkinMatrices(skeleton, pose), &positions, &normals);
      s.lowest_vertex_z = 1e9;
      for (const Eigen::Vector3f& p : positions) {
        s.lowest_vertex_z = std::min(s.lowest_vertex_z, static_cast<double>(p.z()));
      }
      s.volume_m3 = EnclosedVolume(avatar_->mesh, positions);
      s.world_from_joint = skeleton.WorldFromJoint(pose);
      const int source_frame = SourceFrame(f);
      s.upright = source_frame < 290 || source_frame >= 500;
      frames_->push_back(std::move(s));
    }
  }
  static void TearDownTestSuite() {
    delete avatar_;
    delete spec_;
    delete bvh_;
    delete frames_;
    avatar_ = nullptr;
    spec_ = nullptr;
    bvh_ = nullptr;
    frames_ = nullptr;
  }
  void SetUp() override {
    ASSERT_NE(frames_, nullptr) << "the CMU walk did not load: " << CmuPath();
  }

  static int num_frames() { return static_cast<int>(frames_->size()); }
  Eigen::Vector3d Pos(int frame, const std::string& role) const {
    return (*frames_)[frame].world_from_joint[avatar_->skeleton.FindRole(role)].translation;
  }
  // The source frame shown at output frame `frame` (30 fps out of 120).
  static int SourceFrame(int frame) {
    return spec_->motion.bvh_first_frame +
           static_cast<int>(std::lround(frame / (spec_->fps * bvh_->frame_time_s)));
  }

  static Avatar* avatar_;
  static ScenarioSpec* spec_;
  static BvhMotion* bvh_;
  static std::vector<FrameStats>* frames_;
  static double rest_volume_m3_;
};
Avatar* CmuWalkOnDefaultAvatarTest::avatar_ = nullptr;
ScenarioSpec* CmuWalkOnDefaultAvatarTest::spec_ = nullptr;
BvhMotion* CmuWalkOnDefaultAvatarTest::bvh_ = nullptr;
std::vector<FrameStats>* CmuWalkOnDefaultAvatarTest::frames_ = nullptr;
double CmuWalkOnDefaultAvatarTest::rest_volume_m3_ = 0.0;

// The test's assumptions about the avatar at rest: soles on z = 0, facing +Y.
TEST_F(CmuWalkOnDefaultAvatarTest, RestPoseStandsOnTheFloorFacingPlusY) {
  const Skeleton& skeleton = avatar_->skeleton;
  float lowest = 1e9f;
  for (const Eigen::Vector3f& p : avatar_->mesh.positions) lowest = std::min(lowest, p.z());
  EXPECT_NEAR(lowest, 0.0, 1e-4);
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();
  const Eigen::Vector2d facing = Facing(rest[skeleton.FindRole("left_hip")].translation,
                                        rest[skeleton.FindRole("right_hip")].translation);
  EXPECT_GT(facing.y(), 0.999);
  ASSERT_EQ(num_frames(), spec_->num_frames);
}

// In every upright frame some part of the mesh (a sole) is on the floor: the
// lowest vertex is within 3 cm of z = 0. While kneeling the knee may touch
// the floor but the mesh never sinks more than 3 cm into it.
TEST_F(CmuWalkOnDefaultAvatarTest, LowestVertexStaysOnTheFloor) {
  int upright = 0;
  double worst_upright = 0.0, lowest = 1e9;
  for (const FrameStats& s : *frames_) {
    lowest = std::min(lowest, s.lowest_vertex_z);
    if (!s.upright) continue;
    ++upright;
    worst_upright = std::max(worst_upright, std::abs(s.lowest_vertex_z));
  }
  RecordProperty("upright_frames", upright);
  RecordProperty("upright_lowest_vertex_worst_mm", std::to_string(1000 * worst_upright));
  RecordProperty("lowest_vertex_mm", std::to_string(1000 * lowest));
  EXPECT_GT(upright, num_frames() * 3 / 4);
  EXPECT_LT(worst_upright, 0.03);
  EXPECT_GT(lowest, -0.03);
}

// Rotation angle of the twist of q about axis (swing-twist decomposition), degrees.
double TwistDeg(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis) {
  const double along = q.vec().dot(axis.normalized());
  return RadToDeg(2.0 * std::atan2(std::abs(along), std::abs(q.w())));
}

// Limbs are neither flipped nor twisted (measured values in the comments).
//  - Knees bend forward: a bent knee (> 15 deg) lies in front of its hip-ankle
//    line (the facing from the hips).
//  - Elbows flex: with the elbow bent > 20 deg its rotation is a positive turn
//    about its hinge axis in at least 99 % of the frames (479 of 480: the hinge
//    projection picks the smaller upper-arm twist, once a backward bend).
//  - Elbows and knees turn about the avatar's hinge axes only (the retargeting
//    puts them onto those hinges). Twist of the other joints' rotations relative
//    to their parents about their bones (swing-twist): hips < 60 deg (45),
//    ankles < 45 (32), shoulders < 150 (133: the swing-twist split of a large arm
//    swing, plus up to 60 deg of twist that places the elbow's hinge axis, which
//    lies 60 deg from the forearm on this avatar; a flipped arm shows ~180).
//  - Upright: the trunk (pelvis -> neck) within 30 deg of +Z, the shoulders
//    facing within 60 deg of the hips, and a foot on the floor (ankle within
//    3 cm of its rest height) points within 60 deg of the facing (50 while
//    turning).
//  - LBS collapses volume at bent joints (and far more at a twisted one): the
//    enclosed volume stays within 10 % of the rest volume (8 % kneeling).
TEST_F(CmuWalkOnDefaultAvatarTest, NoFlippedOrTwistedLimbs) {
  const Skeleton& skeleton = avatar_->skeleton;
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();
  const double cos30 = std::cos(DegToRad(30.0));
  const std::vector<std::pair<std::string, double>> max_twist_deg = {
      {"hip", 60.0}, {"ankle", 45.0}, {"shoulder", 150.0}};
  const std::map<std::string, std::string> child = {{"shoulder", "elbow"},
                                                    {"elbow", "wrist"},
                                                    {"hip", "knee"},
                                                    {"knee", "ankle"},
                                                    {"ankle", "toe"}};
  int knees_bent = 0, knees_forward = 0, elbows_bent = 0, elbows_front = 0;
  double worst_volume_change = 0.0, worst_foot_deg = 0.0;
  std::map<std::string, double> worst_twist_deg;
  for (int f = 0; f < num_frames(); ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const FrameStats& s = (*frames_)[f];
    const std::vector<Rigid3d>& w = s.world_from_joint;
    const Eigen::Vector2d facing = Facing(Pos(f, "left_hip"), Pos(f, "right_hip"));
    const Eigen::Vector3d facing3(facing.x(), facing.y(), 0.0);
    for (const std::string side : {"left_", "right_"}) {
      const Eigen::Vector3d hip = Pos(f, side + "hip"), knee = Pos(f, side + "knee"),
                            ankle = Pos(f, side + "ankle");
      if (std::acos(std::clamp((knee - hip).normalized().dot((ankle - knee).normalized()), -1.0,
                               1.0)) > DegToRad(15.0)) {
        ++knees_bent;
        if ((knee - 0.5 * (hip + ankle)).dot(facing3) > 0.0) ++knees_forward;
      }
      const Eigen::Vector3d shoulder = Pos(f, side + "shoulder"), elbow = Pos(f, side + "elbow"),
                            wrist = Pos(f, side + "wrist");
      if (std::acos(std::clamp((elbow - shoulder).normalized().dot((wrist - elbow).normalized()),
                               -1.0, 1.0)) > DegToRad(20.0)) {
        ++elbows_bent;
        // Flexion, not hyperextension: a positive turn about the hinge axis (+x at
        // rest flexes an elbow forward).
        const int e = skeleton.FindRole(side + "elbow");
        const Eigen::AngleAxisd local(w[skeleton.joint(e).parent].rotation.inverse() *
                                      w[e].rotation);
        if (local.angle() * local.axis().dot(RestHingeAxis(skeleton, e)) > 0.0) ++elbows_front;
      }
      for (const auto& [joint, limit] : max_twist_deg) {
        const int j = skeleton.FindRole(side + joint);
        const int c = skeleton.FindRole(side + child.at(joint));
        const Eigen::Quaterniond local = w[skeleton.joint(j).parent].rotation.inverse() *
                                         w[j].rotation;  // rest rotations are identities
        const double twist = TwistDeg(local, rest[c].translation - rest[j].translation);
        worst_twist_deg[joint] = std::max(worst_twist_deg[joint], twist);
        EXPECT_LT(twist, limit) << side << joint;
      }
      // Elbows and knees turn about the avatar's hinge axes only.
      for (const char* hinge : {"elbow", "knee"}) {
        const int j = skeleton.FindRole(side + hinge);
        const Eigen::AngleAxisd local(w[skeleton.joint(j).parent].rotation.inverse() *
                                      w[j].rotation);
        if (local.angle() < 1e-6) continue;
        EXPECT_LT(local.axis().cross(RestHingeAxis(skeleton, j)).norm(), 1e-6) << side << hinge;
      }
      const int a = skeleton.FindRole(side + "ankle");
      if (s.upright && w[a].translation.z() - rest[a].translation.z() < 0.03) {
        const Eigen::Vector2d foot = (Pos(f, side + "toe") - ankle).head<2>().normalized();
        const double angle = std::abs(RadToDeg(SignedAngle(facing, foot)));
        worst_foot_deg = std::max(worst_foot_deg, angle);
        EXPECT_LT(angle, 60.0) << side << "foot";
      }
    }
    if (s.upright) {
      EXPECT_GT((Pos(f, "neck") - Pos(f, "pelvis")).normalized().z(), cos30) << "trunk";
      EXPECT_GT(Facing(Pos(f, "left_shoulder"), Pos(f, "right_shoulder")).dot(facing), 0.5)
          << "shoulders";
    }
    worst_volume_change =
        std::max(worst_volume_change, std::abs(s.volume_m3 / rest_volume_m3_ - 1));
  }
  for (const auto& [joint, twist] : worst_twist_deg) {
    RecordProperty("worst_" + joint + "_twist_deg", std::to_string(twist));
  }
  RecordProperty("worst_stance_foot_vs_facing_deg", std::to_string(worst_foot_deg));
  RecordProperty("worst_volume_change_percent", std::to_string(100 * worst_volume_change));
  EXPECT_GT(knees_bent, 50);
  EXPECT_EQ(knees_forward, knees_bent);
  EXPECT_GT(elbows_bent, 50);
  EXPECT_GE(elbows_front, elbows_bent - elbows_bent / 100);
  EXPECT_LT(worst_volume_change, 0.10);
}

// The avatar walks the way the clip's subject faces. The clip's facing comes
// from its own hip joints (converted to Z up and turned about the vertical so
// that its rest facing is the avatar's, +Y, as the retargeter promises); the
// pelvis displacement over each upright 0.5 s window in which it moves at
// walking speed (> 0.8 m/s) must point along it (within 30 deg: the pelvis
// sways), and the avatar's own facing must be the clip's. The clip's
// displacement, turned likewise, has the avatar's direction too (a turn of the
// root motion would show here). The walk itself goes along +Y.
TEST_F(CmuWalkOnDefaultAvatarTest, WalksTheWayTheClipFaces) {
  const int left = bvh_->FindJoint("LeftHip"), right = bvh_->FindJoint("RightHip"),
            hips = bvh_->FindJoint("Hips");
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  ASSERT_GE(hips, 0);
  const Eigen::Matrix3d sfsat_from_bvh_axes = BvhYUpFromSfsatZUp().transpose();
  BvhMotion rest_clip = *bvh_;
  rest_clip.frames.assign(1, std::vector<double>(bvh_->num_channels(), 0.0));
  const std::vector<Rigid3d> bvh_rest = BvhWorldFromJoint(rest_clip, 0);
  const Eigen::Vector2d rest_facing = Facing(sfsat_from_bvh_axes * bvh_rest[left].translation,
                                             sfsat_from_bvh_axes * bvh_rest[right].translation);
  const double turn = SignedAngle(rest_facing, Eigen::Vector2d::UnitY());
  const Eigen::Matrix3d avatar_from_bvh =
      Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * sfsat_from_bvh_axes;

  const int window = static_cast<int>(std::lround(0.5 * spec_->fps));
  int walking = 0;
  double worst_direction_deg = 0.0, worst_facing_deg = 0.0, worst_clip_motion_deg = 0.0;
  Eigen::Vector2d total = Eigen::Vector2d::Zero();
  for (int f = 0; f + window < num_frames(); f += window / 2) {
    if (!(*frames_)[f].upright || !(*frames_)[f + window].upright) continue;
    const Eigen::Vector2d d = (Pos(f + window, "pelvis") - Pos(f, "pelvis")).head<2>();
    if (d.norm() / 0.5 < 0.8) continue;
    ++walking;
    total += d;
    const int mid = f + window / 2;
    const std::vector<Rigid3d> bw = BvhWorldFromJoint(*bvh_, SourceFrame(mid));
    const Eigen::Vector2d clip_facing =
        Facing(avatar_from_bvh * bw[left].translation, avatar_from_bvh * bw[right].translation);
    const Eigen::Vector2d avatar_facing = Facing(Pos(mid, "left_hip"), Pos(mid, "right_hip"));
    const Eigen::Vector2d clip_motion =
        (avatar_from_bvh * (BvhWorldFromJoint(*bvh_, SourceFrame(f + window))[hips].translation -
                            BvhWorldFromJoint(*bvh_, SourceFrame(f))[hips].translation))
            .head<2>();
    worst_direction_deg =
        std::max(worst_direction_deg, std::abs(RadToDeg(SignedAngle(clip_facing, d))));
    worst_facing_deg =
        std::max(worst_facing_deg, std::abs(RadToDeg(SignedAngle(clip_facing, avatar_facing))));
    worst_clip_motion_deg =
        std::max(worst_clip_motion_deg, std::abs(RadToDeg(SignedAngle(clip_motion, d))));
  }
  RecordProperty("walking_windows", walking);
  RecordProperty("worst_walk_vs_clip_facing_deg", std::to_string(worst_direction_deg));
  RecordProperty("worst_avatar_vs_clip_facing_deg", std::to_string(worst_facing_deg));
  RecordProperty("worst_walk_vs_clip_motion_deg", std::to_string(worst_clip_motion_deg));
  EXPECT_GE(walking, 4);
  EXPECT_GT(total.norm(), 1.5);  // about 2.5 m of walking
  EXPECT_GT(total.normalized().y(), 0.95);
  EXPECT_LT(worst_direction_deg, 30.0);
  EXPECT_LT(worst_facing_deg, 1.0);
  EXPECT_LT(worst_clip_motion_deg, 1.0);
}

}  // namespace
}  // namespace sfsat
