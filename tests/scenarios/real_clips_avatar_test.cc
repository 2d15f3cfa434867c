// The library's real motion capture clips (CMU trials on three rigs: the CMU
// skeleton, an iClone rig whose zero pose has every bone pointing up and whose
// clips start with a T-pose, and a DAZ-style rig in metres) retargeted onto the
// default procedural avatar and skinned on the CPU, without rendering:
//  - in the source's rest frame (the T-pose of the iClone clips) the avatar's
//    feet are as at rest: flat, not folded;
//  - whenever a foot is down, the lowest vertex of the mesh is on the floor;
//  - no bone flips between frames: a joint that the retargeting follows freely
//    turns exactly as much as its source joint, and one that the hinge
//    projection adjusts (shoulders, elbows, hips, knees) by at most 30 deg more
//    per source frame (a flip turns by about 180; 17.7 measured, an arm of the
//    CMU walk at 120 fps passing near straight, where the twist that places
//    the hinge changes fastest);
//  - elbows and knees are exact hinges about the avatar's hinge axes.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/geometry/rotation.h"
#include "core/io/bvh.h"
#include "core/skeleton/hinge_axis.h"
#include "core/skeleton/pose_builder.h"
#include "renderer/avatar/procedural_avatar.h"
#include "renderer/avatar/skinning.h"
#include "scenarios/bvh/retarget.h"
#include "scenarios/scenario/scenario.h"

namespace sfsat {
namespace {

struct ClipCase {
  const char* scenario;
  const char* bvh_file;
};

std::string MocapPath(const std::string& file) {
  return std::string(SFSAT_SHARED_DATA_DIR) + "/mocap/" + file;
}

class RealClipOnDefaultAvatarTest : public ::testing::TestWithParam<ClipCase> {
 protected:
  void SetUp() override {
    StatusOr<std::string> path = ResolveScenario(GetParam().scenario);
    ASSERT_TRUE(path.ok()) << path.message();
    StatusOr<ScenarioSpec> spec = ReadScenario(*path);
    ASSERT_TRUE(spec.ok()) << spec.message();
    spec->motion.path = MocapPath(GetParam().bvh_file);
    spec_ = *spec;
    StatusOr<Avatar> avatar = MakeProceduralAvatar(ProceduralAvatarParams());
    ASSERT_TRUE(avatar.ok()) << avatar.message();
    avatar_ = *avatar;
    StatusOr<BvhMotion> bvh = ReadBvh(spec_.motion.path);
    ASSERT_TRUE(bvh.ok()) << bvh.message();
    bvh_ = *bvh;
    StatusOr<RetargetOptions> options = ReadRetargetMap(spec_.motion.retarget_map);
    ASSERT_TRUE(options.ok()) << options.message();
    options_ = *options;
    options_.first_frame = spec_.motion.bvh_first_frame;
    options_.target_fps = 0.0;  // source frames, so that each compares with its BVH frame
    options_.num_frames = std::min(240, bvh_.num_frames() - options_.first_frame);
    StatusOr<std::vector<SkeletonPose>> poses =
        RetargetBvh(bvh_, avatar_.skeleton, options_, &summary_);
    ASSERT_TRUE(poses.ok()) << poses.message();
    poses_ = *poses;
  }

  ScenarioSpec spec_;
  Avatar avatar_;
  BvhMotion bvh_;
  RetargetOptions options_;
  RetargetSummary summary_;
  std::vector<SkeletonPose> poses_;
};

TEST_P(RealClipOnDefaultAvatarTest, FeetAreFlatInTheRestFrame) {
  // The rest frame of the clip, or for a zero-pose rig a clip of one zero frame.
  BvhMotion source = bvh_;
  RetargetOptions at_rest = options_;
  if (options_.rest_frame < 0) {
    source.frames.assign(1, std::vector<double>(bvh_.num_channels(), 0.0));
    at_rest.first_frame = 0;
  } else {
    at_rest.first_frame = options_.rest_frame;
  }
  at_rest.num_frames = 1;
  at_rest.place_on_ground = false;
  StatusOr<std::vector<SkeletonPose>> pose = RetargetBvh(source, avatar_.skeleton, at_rest);
  ASSERT_TRUE(pose.ok()) << pose.message();
  const Skeleton& skeleton = avatar_.skeleton;
  const std::vector<Rigid3d> world = skeleton.WorldFromJoint(pose->front());
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();
  for (const std::string side : {"left", "right"}) {
    // Only the heading may differ from rest: the sole stays level.
    const int ankle = skeleton.FindRole(side + "_ankle"), toe = skeleton.FindRole(side + "_toe");
    const Eigen::Vector3d foot = world[toe].translation - world[ankle].translation;
    const Eigen::Vector3d foot_rest = rest[toe].translation - rest[ankle].translation;
    const double pitch = std::asin(foot.normalized().z()) - std::asin(foot_rest.normalized().z());
    EXPECT_LT(std::abs(RadToDeg(pitch)), 1.0) << side;
    const Eigen::Vector3d sole = world[ankle].rotation * Eigen::Vector3d::UnitZ();
    EXPECT_GT(sole.z(), std::cos(DegToRad(5.0))) << side << " foot tilted";
  }
}

TEST_P(RealClipOnDefaultAvatarTest, LowestVertexIsOnTheFloorWhenAFootIsDown) {
  const Skeleton& skeleton = avatar_.skeleton;
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();
  std::vector<int> feet;
  for (const char* role : {"left_ankle", "right_ankle", "left_toe", "right_toe"}) {
    feet.push_back(skeleton.FindRole(role));
  }
  std::vector<Eigen::Vector3f> positions, normals;
  int down = 0, samples = 0;
  double worst = 0.0;
  for (size_t f = 0; f < poses_.size(); f += 4) {
    ++samples;
    const std::vector<Rigid3d> world = skeleton.WorldFromJoint(poses_[f]);
    double clearance = 1e9;
    for (int j : feet) {
      clearance = std::min(clearance, world[j].translation.z() - rest[j].translation.z());
    }
    if (clearance > 0.01) continue;  // no foot down: a step or a jump
    ++down;
    SkinMesh(avatar_.mesh, SkinMatrices(skeleton, poses_[f]), &positions, &normals);
    double lowest = 1e9;
    for (const Eigen::Vector3f& p : positions) lowest = std::min(lowest, double(p.z()));
    worst = std::max(worst, std::abs(lowest));
    EXPECT_LT(std::abs(lowest), 0.03) << "frame " << f;
  }
  RecordProperty("worst_lowest_vertex_mm", std::to_string(1000.0 * worst));
  EXPECT_GT(down, samples / 8);
}

bool MovedByHingeProjection(const std::string& role) {
  for (const char* part : {"shoulder", "elbow", "hip", "knee"}) {
    if (role.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST_P(RealClipOnDefaultAvatarTest, NoBoneFlipsBetweenFrames) {
  const Skeleton& skeleton = avatar_.skeleton;
  std::vector<Rigid3d> prev = skeleton.WorldFromJoint(poses_[0]);
  std::vector<Rigid3d> bvh_prev = BvhWorldFromJoint(bvh_, options_.first_frame);
  double worst_free = 0.0, worst_projected = 0.0;
  for (size_t f = 1; f < poses_.size(); ++f) {
    const std::vector<Rigid3d> now = skeleton.WorldFromJoint(poses_[f]);
    const std::vector<Rigid3d> bvh_now =
        BvhWorldFromJoint(bvh_, options_.first_frame + static_cast<int>(f));
    for (const auto& [role, name] : options_.role_to_bvh_joint) {
      const int j = skeleton.FindRole(role), b = bvh_.FindJoint(name);
      const double excess = RadToDeg(GeodesicAngleRad(prev[j].rotation, now[j].rotation) -
                                     GeodesicAngleRad(bvh_prev[b].rotation, bvh_now[b].rotation));
      if (MovedByHingeProjection(role)) {
        worst_projected = std::max(worst_projected, excess);
      } else {
        worst_free = std::max(worst_free, excess);
      }
    }
    prev = now;
    bvh_prev = bvh_now;
  }
  RecordProperty("worst_projected_excess_deg", std::to_string(worst_projected));
  EXPECT_LT(worst_free, 1e-6);
  EXPECT_LT(worst_projected, 30.0);
}

TEST_P(RealClipOnDefaultAvatarTest, ElbowsAndKneesAreHingesOfTheAvatar) {
  const Skeleton& skeleton = avatar_.skeleton;
  ASSERT_EQ(summary_.hinges.size(), 4u);
  for (const SkeletonPose& pose : poses_) {
    const auto deltas = RoleRotationsFromPose(skeleton, pose);
    for (const char* role : {"left_elbow", "right_elbow", "left_knee", "right_knee"}) {
      const int j = skeleton.FindRole(role);
      const Eigen::AngleAxisd aa(deltas.at(j));
      if (aa.angle() < 1e-6) continue;
      const double off_axis = std::abs(aa.axis().cross(RestHingeAxis(skeleton, j)).norm());
      EXPECT_LT(off_axis, 1e-6) << role;
    }
  }
  for (const RetargetHingeResidual& h : summary_.hinges) {
    // Off only near a straight limb (the twist fades out) or beyond the hinge's
    // reach (an arm hanging 30 deg out cannot fold past 120 deg about world x).
    EXPECT_LT(h.direction_error_max_deg, 20.0) << h.role;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Clips, RealClipOnDefaultAvatarTest,
    ::testing::Values(ClipCase{"walk_cmu", "cmu_131_01_start_walk_stop.bvh"},
                      ClipCase{"jump_cmu", "cmu_02_04_jump_balance_iclone.bvh"},
                      ClipCase{"basketball_cmu", "cmu_06_14_basketball_iclone.bvh"},
                      ClipCase{"salsa_cmu", "cmu_61_05_salsa_daz.bvh"}),
    [](const ::testing::TestParamInfo<ClipCase>& info) { return info.param.scenario; });

}  // namespace
}  // namespace sfsat
