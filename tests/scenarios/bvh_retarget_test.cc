// Tests of scenarios/bvh/retarget.h: the joint-map reader (hostile inputs), an
// oracle round trip (skeleton motion -> BVH -> same skeleton), rest-pose
// correction (T-pose BVH onto an A-pose target), and the CMU walk on a simple
// 1.75 m humanoid: bone lengths kept, bones along the BVH bones, walk direction,
// feet on the ground, knees bending forward, no flips, resampling.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include "core/geometry/rotation.h"
#include "core/skeleton/body_model.h"
#include "core/skeleton/hinge_axis.h"
#include "core/skeleton/pose_builder.h"
#include "scenarios/bvh/retarget.h"

namespace sfsat {
namespace {

using ::testing::HasSubstr;

std::string CmuPath() {
  return std::string(SFSAT_SHARED_DATA_DIR) + "/mocap/cmu_131_01_start_walk_stop.bvh";
}
std::string CmuMapPath() {
  return (std::filesystem::path(__FILE__).parent_path() /
          "../../scenarios/data/maps/cmu_to_canonical.yaml")
      .lexically_normal()
      .string();
}
std::string TmpDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/bvh_retarget_test/" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

// A humanoid with canonical roles as joint names, Z up, facing +Y, right side
// towards +X, proportions of a 1.75 m person (times `scale`), arms abducted by
// `arm_abduction_deg` from hanging straight down. With `rest_rotation_seed` != 0
// the joint frames get random rest rotations (positions unchanged); otherwise
// they are world-aligned.
Skeleton Humanoid(double arm_abduction_deg = 30.0, double scale = 1.0,
                  unsigned rest_rotation_seed = 0) {
  const double a = DegToRad(arm_abduction_deg);
  struct Spec {
    std::string role;
    std::string parent;
    Eigen::Vector3d p;
  };
  std::vector<Spec> specs = {
      {"pelvis", "", {0, 0, 0.95}},     {"spine", "pelvis", {0, 0, 1.05}},
      {"chest", "spine", {0, 0, 1.30}}, {"neck", "chest", {0, 0, 1.50}},
      {"head", "neck", {0, 0, 1.60}},
  };
  for (const double side : {-1.0, 1.0}) {  // left is -X
    const std::string s = side < 0 ? "left_" : "right_";
    const Eigen::Vector3d shoulder(side * 0.19, 0, 1.45);
    const Eigen::Vector3d arm_dir(side * std::sin(a), 0, -std::cos(a));
    specs.push_back({s + "clavicle", "chest", {side * 0.04, 0, 1.45}});
    specs.push_back({s + "shoulder", s + "clavicle", shoulder});
    specs.push_back({s + "elbow", s + "shoulder", shoulder + 0.29 * arm_dir});
    specs.push_back({s + "wrist", s + "elbow", shoulder + 0.54 * arm_dir});
  }
  for (const double side : {-1.0, 1.0}) {
    const std::string s = side < 0 ? "left_" : "right_";
    specs.push_back({s + "hip", "pelvis", {side * 0.09, 0, 0.90}});
    specs.push_back({s + "knee", s + "hip", {side * 0.09, 0.0, 0.49}});
    specs.push_back({s + "ankle", s + "knee", {side * 0.09, -0.01, 0.08}});
    specs.push_back({s + "toe", s + "ankle", {side * 0.09, 0.13, 0.025}});
  }
  std::mt19937 rng(rest_rotation_seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Joint> joints;
  std::vector<Eigen::Quaterniond> world_rot;
  std::map<std::string, int> index;
  for (const Spec& spec : specs) {
    const Eigen::Quaterniond r =
        rest_rotation_seed ? QuaternionFromAngleAxis(Eigen::Vector3d(u(rng), u(rng), u(rng)))
                           : Eigen::Quaterniond::Identity();
    Joint j;
    j.name = spec.role;
    j.role = spec.role;
    if (spec.parent.empty()) {
      j.parent_from_joint_rest = Rigid3d(r, scale * spec.p);
    } else {
      const int p = index.at(spec.parent);
      j.parent = p;
      const Eigen::Quaterniond& rp = world_rot[p];
      j.parent_from_joint_rest =
          Rigid3d(rp.conjugate() * r, rp.conjugate() * (scale * spec.p - scale * specs[p].p));
    }
    index[spec.role] = static_cast<int>(joints.size());
    joints.push_back(j);
    world_rot.push_back(r);
  }
  Skeleton skeleton(joints);
  EXPECT_TRUE(skeleton.Validate().ok()) << skeleton.Validate().message();
  return skeleton;
}

RetargetOptions IdentityMap(const Skeleton& s) {
  RetargetOptions o;
  for (const Joint& j : s.joints()) o.role_to_bvh_joint[j.role] = j.name;
  return o;
}

std::string WriteText(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = TmpDir(dir) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// --- Joint map reader.
TEST(ReadRetargetMapTest, ReadsTheCmuMap) {
  StatusOr<RetargetOptions> o = ReadRetargetMap(CmuMapPath());
  ASSERT_TRUE(o.ok()) << o.message();
  EXPECT_DOUBLE_EQ(o->bvh_units_to_m, 0.05644);
  EXPECT_TRUE(o->bvh_y_up);
  EXPECT_EQ(o->rest_frame, -1);
  EXPECT_TRUE(o->project_hinges);
  // Every canonical role but the clavicles (left to follow the chest).
  EXPECT_EQ(o->role_to_bvh_joint.size(), CanonicalRoles().size() - 2);
  EXPECT_EQ(o->role_to_bvh_joint.count("left_clavicle"), 0u);
  EXPECT_EQ(o->role_to_bvh_joint.at("left_knee"), "LeftKnee");
  EXPECT_EQ(o->role_to_bvh_joint.at("pelvis"), "Hips");
}

// Every library map names joints its clips have, none of them an End Site.
TEST(ReadRetargetMapTest, LibraryMapsNameJointsOfTheirClips) {
  const std::string maps = std::string(SFSAT_SOURCE_DIR) + "/scenarios/data/maps/";
  const std::string mocap = std::string(SFSAT_SHARED_DATA_DIR) + "/mocap/";
  for (const auto& [map, clips] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"cmu_to_canonical.yaml", {"cmu_131_01_start_walk_stop.bvh"}},
           {"iclone_to_canonical.yaml",
            {"cmu_02_04_jump_balance_iclone.bvh", "cmu_06_14_basketball_iclone.bvh"}},
           {"daz_to_canonical.yaml", {"cmu_61_05_salsa_daz.bvh"}}}) {
    StatusOr<RetargetOptions> o = ReadRetargetMap(maps + map);
    ASSERT_TRUE(o.ok()) << o.message();
    for (const std::string& clip : clips) {
      StatusOr<BvhMotion> bvh = ReadBvh(mocap + clip);
      ASSERT_TRUE(bvh.ok()) << bvh.message();
      for (const auto& [role, name] : o->role_to_bvh_joint) {
        const int j = bvh->FindJoint(name);
        ASSERT_GE(j, 0) << clip << ": " << name;
        EXPECT_FALSE(bvh->joints[j].is_end_site) << clip << ": " << name;
      }
      EXPECT_LT(o->rest_frame, bvh->num_frames()) << clip;
    }
  }
}

TEST(ReadRetargetMapTest, RejectsHostileMaps) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"joints: {pelvis: Hips, left_elbo: LeftElbow}\n",
       "map.yaml: field 'joints.left_elbo' (line 1): 'left_elbo' is not a canonical role"},
      {"joints:\n  pelvis: Hips\n  left_knee: [a, b]\n",
       "map.yaml: field 'joints.left_knee' (line 3): expected a BVH joint name, got a sequence"},
      {"units_to_m: 0.05\n", "map.yaml: missing field 'joints'"},
      {"joints: []\n", "field 'joints' (line 1): expected a non-empty map"},
      {"up_axis: x\njoints: {pelvis: Hips}\n",
       "map.yaml: field 'up_axis' (line 1): expected y or z, got 'x'"},
      {"units_to_m: cm\njoints: {pelvis: Hips}\n",
       "map.yaml: field 'units_to_m' (line 1): expected a number >= 0"},
      {"units_to_m: -1\njoints: {pelvis: Hips}\n", "expected a number >= 0"},
      {"scale: 2\njoints: {pelvis: Hips}\n", "map.yaml: field 'scale' (line 1): unknown field"},
      {"joints: {left_knee: LeftKnee}\n",
       "map.yaml: RetargetOptions.role_to_bvh_joint: expected an entry for 'pelvis'"},
      {"joints: {pelvis: Hips\n", "map.yaml: YAML syntax error (line"},
      {"joints: " + std::string(600, '[') + std::string(600, ']') + "\n",
       "map.yaml: YAML syntax error (line 1): nested deeper than"},
      {"joints: {pelvis: Hips, pelvis: Root}\n",
       "map.yaml: line 1: key 'pelvis' is given twice (first at line 1)"},
      {"- a\n- b\n", "map.yaml: expected a map with 'joints', got a sequence"},
      {"rest_pose: -3\njoints: {pelvis: Hips}\n",
       "map.yaml: field 'rest_pose' (line 1): expected zero (the zero pose) or a source frame"},
      {"rest_pose: first\njoints: {pelvis: Hips}\n", "field 'rest_pose' (line 1)"},
      {"hinges: yes\njoints: {pelvis: Hips}\n",
       "map.yaml: field 'hinges' (line 1): expected project or free, got 'yes'"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteText("maps", "map.yaml", c.text);
    StatusOr<RetargetOptions> o = ReadRetargetMap(path);
    ASSERT_FALSE(o.ok()) << c.text;
    EXPECT_THAT(o.message(), HasSubstr(c.expected)) << c.text;
  }
  EXPECT_THAT(ReadRetargetMap("/nonexistent/map.yaml").message(),
              HasSubstr("/nonexistent/map.yaml: cannot open the joint map"));
}

TEST(RetargetOptionsTest, CheckNamesTheField) {
  RetargetOptions o;
  o.role_to_bvh_joint["pelvis"] = "Hips";
  EXPECT_TRUE(o.Check().ok());
  RetargetOptions bad = o;
  bad.num_frames = 0;
  EXPECT_THAT(bad.Check().message(), HasSubstr("RetargetOptions.num_frames"));
  bad = o;
  bad.target_fps = -1;
  EXPECT_THAT(bad.Check().message(), HasSubstr("RetargetOptions.target_fps"));
  bad = o;
  bad.first_frame = -2;
  EXPECT_THAT(bad.Check().message(), HasSubstr("RetargetOptions.first_frame"));
  bad = o;
  bad.role_to_bvh_joint["elbow"] = "LeftElbow";
  EXPECT_THAT(bad.Check().message(), HasSubstr("'elbow' is not a canonical role"));
  bad = o;
  bad.ground_percentile = 80;
  EXPECT_THAT(bad.Check().message(), HasSubstr("RetargetOptions.ground_percentile"));
}

// --- Oracle: a BVH made from the target's own motion retargets back onto it.
TEST(RetargetBvhTest, SkeletonMotionRoundTripsThroughBvh) {
  const Skeleton skeleton = Humanoid(30.0, 1.0, /*rest_rotation_seed=*/5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<SkeletonPose> poses;
  for (int f = 0; f < 10; ++f) {
    SkeletonPose p = SkeletonPose::Rest(skeleton.num_joints());
    for (auto& q : p.local_rotations) {
      q = QuaternionFromAngleAxis(0.8 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    }
    p.root_translation = Eigen::Vector3d(u(rng), u(rng), 0.2 * u(rng));
    poses.push_back(p);
  }
  StatusOr<BvhMotion> bvh = SkeletonMotionToBvh(skeleton, poses, 25.0);
  ASSERT_TRUE(bvh.ok()) << bvh.message();
  const std::string path = TmpDir("oracle") + "/motion.bvh";
  ASSERT_TRUE(WriteBvh(path, *bvh).ok());
  StatusOr<BvhMotion> read = ReadBvh(path);
  ASSERT_TRUE(read.ok()) << read.message();

  RetargetOptions options = IdentityMap(skeleton);
  options.horizontal_placement = HorizontalPlacement::kKeepBvh;
  options.place_on_ground = false;
  options.project_hinges = false;  // the random elbows and knees are no hinges
  RetargetSummary summary;
  StatusOr<std::vector<SkeletonPose>> out = RetargetBvh(*read, skeleton, options, &summary);
  ASSERT_TRUE(out.ok()) << out.message();
  ASSERT_EQ(out->size(), poses.size());
  EXPECT_TRUE(summary.hinges.empty());
  EXPECT_NEAR(summary.fps, 25.0, 1e-9);
  EXPECT_NEAR(summary.leg_ratio, 1.0, 1e-9);
  EXPECT_NEAR(summary.facing_correction_deg, 0.0, 1e-9);
  double max_pos = 0.0, max_rot = 0.0;
  for (size_t f = 0; f < poses.size(); ++f) {
    const std::vector<Rigid3d> want = skeleton.WorldFromJoint(poses[f]);
    const std::vector<Rigid3d> got = skeleton.WorldFromJoint((*out)[f]);
    for (int j = 0; j < skeleton.num_joints(); ++j) {
      max_pos = std::max(max_pos, (want[j].translation - got[j].translation).norm());
      max_rot = std::max(max_rot, GeodesicAngleRad(want[j].rotation, got[j].rotation));
    }
  }
  EXPECT_LT(max_pos, 1e-6);
  EXPECT_LT(max_rot, 1e-6);
}

// Elbows and knees that are exact hinges about the target's own axes (as scripts
// make them), with every other joint moved at random, come back through a BVH and
// the hinge projection with the same flexion and the same positions.
TEST(RetargetBvhTest, HingeFlexionRoundTripsThroughBvh) {
  const Skeleton skeleton = Humanoid(30.0, 1.0, /*rest_rotation_seed=*/5);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<SkeletonPose> poses;
  std::vector<std::map<std::string, double>> flexion_deg;
  for (int f = 0; f < 10; ++f) {
    std::map<int, Eigen::Quaterniond> deltas;
    std::map<std::string, double> flex;
    for (int j = 0; j < skeleton.num_joints(); ++j) {
      const std::string& role = skeleton.joint(j).role;
      if (IsHingeRole(role)) {
        const double sign = role.find("elbow") != std::string::npos ? 1.0 : -1.0;
        flex[role] = sign * (20.0 + 50.0 * (u(rng) + 1.0));  // 20..120 deg
        deltas[j] =
            Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(flex[role]), RestHingeAxis(skeleton, j)));
      } else {
        deltas[j] = QuaternionFromAngleAxis(0.5 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
      }
    }
    poses.push_back(PoseFromRoleRotations(skeleton, deltas, Eigen::Vector3d(u(rng), u(rng), 0)));
    flexion_deg.push_back(flex);
  }
  StatusOr<BvhMotion> bvh = SkeletonMotionToBvh(skeleton, poses, 25.0);
  ASSERT_TRUE(bvh.ok()) << bvh.message();
  RetargetOptions options = IdentityMap(skeleton);
  options.horizontal_placement = HorizontalPlacement::kKeepBvh;
  options.place_on_ground = false;
  RetargetSummary summary;
  StatusOr<std::vector<SkeletonPose>> out = RetargetBvh(*bvh, skeleton, options, &summary);
  ASSERT_TRUE(out.ok()) << out.message();
  ASSERT_EQ(summary.hinges.size(), 4u);
  for (const RetargetHingeResidual& h : summary.hinges) {
    EXPECT_LT(h.residual_max_deg, 1e-6) << h.role;
    EXPECT_LT(h.upper_twist_max_deg, 1e-6) << h.role;
  }
  for (size_t f = 0; f < poses.size(); ++f) {
    const auto deltas = RoleRotationsFromPose(skeleton, (*out)[f]);
    for (const auto& [role, flex] : flexion_deg[f]) {
      const int j = skeleton.FindRole(role);
      const Eigen::AngleAxisd aa(deltas.at(j));
      const double signed_deg = RadToDeg(aa.angle()) * aa.axis().dot(RestHingeAxis(skeleton, j));
      EXPECT_NEAR(signed_deg, flex, 1e-6) << role << " frame " << f;
    }
    const std::vector<Rigid3d> want = skeleton.WorldFromJoint(poses[f]);
    const std::vector<Rigid3d> got = skeleton.WorldFromJoint((*out)[f]);
    for (int j = 0; j < skeleton.num_joints(); ++j) {
      EXPECT_LT((want[j].translation - got[j].translation).norm(), 1e-6);
    }
  }
}

// A T-pose BVH (arms horizontal) at its rest pose puts an A-pose target into a
// T-pose: the rest-pose correction.
TEST(RetargetBvhTest, TPoseBvhMapsOntoAPoseTarget) {
  const Skeleton source = Humanoid(90.0, 1.3);  // T-pose, bigger person
  const Skeleton target = Humanoid(30.0, 1.0, /*rest_rotation_seed=*/9);
  StatusOr<BvhMotion> bvh =
      SkeletonMotionToBvh(source, {SkeletonPose::Rest(source.num_joints())}, 30.0);
  ASSERT_TRUE(bvh.ok()) << bvh.message();
  RetargetOptions options = IdentityMap(source);
  options.horizontal_placement = HorizontalPlacement::kKeepBvh;
  RetargetSummary summary;
  StatusOr<std::vector<SkeletonPose>> out = RetargetBvh(*bvh, target, options, &summary);
  ASSERT_TRUE(out.ok()) << out.message();
  EXPECT_NEAR(summary.leg_ratio, 1.0 / 1.3, 1e-9);
  const std::vector<Rigid3d> w = target.WorldFromJoint(out->front());
  for (const char* side : {"left_", "right_"}) {
    const Eigen::Vector3d s = w[target.FindRole(std::string(side) + "shoulder")].translation;
    const Eigen::Vector3d e = w[target.FindRole(std::string(side) + "elbow")].translation;
    const Eigen::Vector3d h = w[target.FindRole(std::string(side) + "wrist")].translation;
    EXPECT_NEAR(e.z(), s.z(), 1e-9) << side;
    EXPECT_NEAR(h.z(), s.z(), 1e-9) << side;
    EXPECT_NEAR((e - s).norm(), 0.29, 1e-9);  // the target's own bone length
  }
  // The legs are the target's rest legs: feet at their rest heights (on the ground).
  const std::vector<Rigid3d> rest = target.WorldFromJointRest();
  for (const char* role : {"left_ankle", "right_toe"}) {
    const int j = target.FindRole(role);
    EXPECT_LT((w[j].translation - rest[j].translation).norm(), 1e-9) << role;
  }
}

TEST(RetargetBvhTest, RejectsBadMaps) {
  const Skeleton skeleton = Humanoid();
  StatusOr<BvhMotion> bvh =
      SkeletonMotionToBvh(skeleton, {SkeletonPose::Rest(skeleton.num_joints())}, 30.0);
  ASSERT_TRUE(bvh.ok());
  RetargetOptions options = IdentityMap(skeleton);
  options.role_to_bvh_joint["left_knee"] = "LeftKnee";
  EXPECT_THAT(
      RetargetBvh(*bvh, skeleton, options).message(),
      HasSubstr("role 'left_knee' maps to BVH joint 'LeftKnee', which the BVH does not have"));
  options = IdentityMap(skeleton);
  options.role_to_bvh_joint["head"] = "head_end_site";
  EXPECT_THAT(RetargetBvh(*bvh, skeleton, options).message(), HasSubstr("an End Site"));
  options = IdentityMap(skeleton);
  options.num_frames = 2;
  EXPECT_THAT(RetargetBvh(*bvh, skeleton, options).message(),
              HasSubstr("2 frames asked from frame 0, but the clip holds 1"));
  options = IdentityMap(skeleton);
  options.first_frame = 1;
  EXPECT_THAT(RetargetBvh(*bvh, skeleton, options).message(),
              HasSubstr("first_frame 1 is past the clip's 1 frames"));
  options = IdentityMap(skeleton);
  options.rest_frame = 5;
  EXPECT_THAT(RetargetBvh(*bvh, skeleton, options).message(),
              HasSubstr("rest_pose: frame 5 is past the clip's 1 frames"));
  // A target without some mapped roles: they are ignored and reported.
  std::vector<Joint> joints(skeleton.joints().begin(), skeleton.joints().begin() + 5);
  const Skeleton torso(joints);
  RetargetSummary summary;
  options = IdentityMap(skeleton);
  ASSERT_TRUE(RetargetBvh(*bvh, torso, options, &summary).ok());
  EXPECT_EQ(summary.ignored_roles.size(), skeleton.num_joints() - 5u);
}

// --- The CMU walk on the humanoid.
class CmuWalkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(std::filesystem::exists(CmuPath()))
        << "third-party test data missing: " << CmuPath();
    StatusOr<BvhMotion> bvh = ReadBvh(CmuPath());
    ASSERT_TRUE(bvh.ok()) << bvh.message();
    StatusOr<RetargetOptions> options = ReadRetargetMap(CmuMapPath());
    ASSERT_TRUE(options.ok()) << options.message();
    bvh_ = new BvhMotion(*bvh);
    options_ = new RetargetOptions(*options);
    target_ = new Skeleton(Humanoid());
    summary_ = new RetargetSummary;
    StatusOr<std::vector<SkeletonPose>> poses = RetargetBvh(*bvh_, *target_, *options_, summary_);
    ASSERT_TRUE(poses.ok()) << poses.message();
    poses_ = new std::vector<SkeletonPose>(*poses);
    world_ = new std::vector<std::vector<Rigid3d>>;
    for (const SkeletonPose& p : *poses_) world_->push_back(target_->WorldFromJoint(p));
  }
  static void TearDownTestSuite() {
    delete bvh_;
    delete options_;
    delete target_;
    delete summary_;
    delete poses_;
    delete world_;
  }
  void SetUp() override {
    ASSERT_NE(poses_, nullptr) << "the CMU walk did not load: " << CmuPath();
  }
  int Role(const std::string& role) const { return target_->FindRole(role); }
  Eigen::Vector3d Pos(int frame, const std::string& role) const {
    return (*world_)[frame][Role(role)].translation;
  }

  static BvhMotion* bvh_;
  static RetargetOptions* options_;
  static Skeleton* target_;
  static RetargetSummary* summary_;
  static std::vector<SkeletonPose>* poses_;
  static std::vector<std::vector<Rigid3d>>* world_;
};
BvhMotion* CmuWalkTest::bvh_ = nullptr;
RetargetOptions* CmuWalkTest::options_ = nullptr;
Skeleton* CmuWalkTest::target_ = nullptr;
RetargetSummary* CmuWalkTest::summary_ = nullptr;
std::vector<SkeletonPose>* CmuWalkTest::poses_ = nullptr;
std::vector<std::vector<Rigid3d>>* CmuWalkTest::world_ = nullptr;

TEST_F(CmuWalkTest, KeepsEveryFrameAndTheTargetBoneLengths) {
  ASSERT_EQ(poses_->size(), 994u);
  EXPECT_NEAR(summary_->fps, 120.0, 0.01);
  const std::vector<Rigid3d> rest = target_->WorldFromJointRest();
  double max_error = 0.0;
  for (const auto& world : *world_) {
    for (int j = 1; j < target_->num_joints(); ++j) {
      const int p = target_->joint(j).parent;
      const double want = (rest[j].translation - rest[p].translation).norm();
      max_error = std::max(max_error,
                           std::abs((world[j].translation - world[p].translation).norm() - want));
    }
  }
  EXPECT_LT(max_error, 1e-9);
  // CMU leg (hip + shin) is about 14.3 units; the humanoid's 0.82 m.
  EXPECT_NEAR(summary_->leg_ratio * 0.82 / 0.82, summary_->root_scale, 1e-12);
  EXPECT_GT(summary_->leg_ratio, 0.04);
  EXPECT_LT(summary_->leg_ratio, 0.07);
}

// Every mapped bone points along the BVH bone (converted to Z up and turned).
TEST_F(CmuWalkTest, BonesFollowTheBvhBones) {
  const Eigen::Matrix3d m =
      Eigen::AngleAxisd(DegToRad(summary_->facing_correction_deg), Eigen::Vector3d::UnitZ())
          .toRotationMatrix() *
      BvhYUpFromSfsatZUp().transpose();
  // Limbs: bones between two mapped joints with no unmapped BVH
  // joint between them (the spine and neck have some, Chest and Neck, whose
  // rotations the next mapped joint picks up instead).
  const std::vector<std::pair<std::string, std::string>> bones = {
      {"left_hip", "left_knee"},      {"left_knee", "left_ankle"},
      {"right_hip", "right_knee"},    {"right_shoulder", "right_elbow"},
      {"right_elbow", "right_wrist"}, {"left_shoulder", "left_elbow"}};
  double max_angle = 0.0;
  std::map<std::string, double> max_hinge_angle;
  for (int f = 0; f < bvh_->num_frames(); f += 7) {
    const std::vector<Rigid3d> bw = BvhWorldFromJoint(*bvh_, f);
    for (const auto& [a, b] : bones) {
      const Eigen::Vector3d want =
          m * (bw[bvh_->FindJoint(options_->role_to_bvh_joint.at(b))].translation -
               bw[bvh_->FindJoint(options_->role_to_bvh_joint.at(a))].translation);
      const Eigen::Vector3d got = Pos(f, b) - Pos(f, a);
      const double angle =
          std::acos(std::clamp(want.normalized().dot(got.normalized()), -1.0, 1.0));
      if (IsHingeRole(a)) {
        // The lower bone of a hinge: as close as the hinge reaches, as the summary says.
        max_hinge_angle[a] = std::max(max_hinge_angle[a], angle);
      } else {
        max_angle = std::max(max_angle, angle);
      }
    }
  }
  EXPECT_LT(RadToDeg(max_angle), 1e-4);
  for (const RetargetHingeResidual& h : summary_->hinges) {
    EXPECT_LE(RadToDeg(max_hinge_angle[h.role]), h.direction_error_max_deg + 1e-6) << h.role;
  }
}

// Walks forward (the way the pelvis faces), mostly horizontally, more than 1 m.
// The clip starts standing, kneels down and turns (frames ~200-500), walks about
// 2.5 m and stops.
TEST_F(CmuWalkTest, WalksForwardInAConsistentDirection) {
  const int n = static_cast<int>(poses_->size());
  const Eigen::Vector3d d = Pos(n - 1, "pelvis") - Pos(0, "pelvis");
  EXPECT_GT(d.head<2>().norm(), 1.0);
  EXPECT_LT(std::abs(d.z()), 0.1);
  // Per 0.25 s: wherever the pelvis moves at walking speed (> 1 m/s) it moves the
  // way the body faces ((left_hip - right_hip) x up, as the retargeter defines it).
  int walking = 0, forward = 0;
  Eigen::Vector2d mean_facing = Eigen::Vector2d::Zero();
  for (int f = 0; f + 30 < n; f += 30) {
    const Eigen::Vector3d v = (Pos(f + 30, "pelvis") - Pos(f, "pelvis")) / 0.25;
    const Eigen::Vector3d facing =
        (Pos(f, "left_hip") - Pos(f, "right_hip")).cross(Eigen::Vector3d::UnitZ());
    if (v.head<2>().norm() < 1.0) continue;
    ++walking;
    mean_facing += facing.head<2>().normalized();
    if (v.head<2>().normalized().dot(facing.head<2>().normalized()) > 0.7) ++forward;
  }
  EXPECT_GE(walking, 6);
  EXPECT_EQ(forward, walking);
  // The net displacement is along the walking direction.
  EXPECT_GT(d.head<2>().normalized().dot(mean_facing.normalized()), 0.9);
}

// Feet on the ground. Per frame, the clearance is the lowest height of a foot
// joint (ankle, toe) above its own rest height, where the avatar's sole touches
// z = 0. The clip stands, kneels down on the left knee and gets up again
// (frames ~290-500: the lowest foot is then on tucked toes, its toe joint a few
// cm up, physically right for a foot without toe tips), walks ~2.5 m and stops.
// Upright (outside the kneel) some foot is down in every frame: the lowest foot
// joint is within 3 cm of the ground (the lead's mesh check: lowest vertex
// within 3 cm of z = 0 in stance). A planted foot (slower than 0.15 m/s) that is
// not the lowest can be higher: the CMU subject's legs are not the target's, so
// the two feet of a two-footed stance can differ by a few cm without leg IK.
TEST_F(CmuWalkTest, FeetStayOnTheGround) {
  const std::vector<Rigid3d> rest = target_->WorldFromJointRest();
  const double fps = summary_->fps;
  double worst_lowest = 0.0, worst_planted = 0.0, lowest = 1e9, lowest_z = 1e9;
  int upright_frames = 0;
  for (size_t f = 1; f + 1 < world_->size(); ++f) {
    const bool upright = f < 290 || f >= 500;
    double c = 1e9;
    for (const std::string side : {"left_", "right_"}) {
      double foot_height = 1e9, foot_speed = 1e9;
      for (const std::string joint : {"ankle", "toe"}) {
        const int j = Role(side + joint);
        const double h = (*world_)[f][j].translation.z() - rest[j].translation.z();
        const double speed =
            ((*world_)[f + 1][j].translation - (*world_)[f - 1][j].translation).norm() * fps / 2;
        foot_height = std::min(foot_height, h);
        foot_speed = std::min(foot_speed, speed);
        lowest_z = std::min(lowest_z, (*world_)[f][j].translation.z());
      }
      c = std::min(c, foot_height);
      lowest = std::min(lowest, foot_height);
      if (upright && foot_speed < 0.15) worst_planted = std::max(worst_planted, foot_height);
    }
    if (upright) {
      ++upright_frames;
      worst_lowest = std::max(worst_lowest, std::abs(c));
    }
  }
  RecordProperty("upright_lowest_foot_worst_mm", std::to_string(1000 * worst_lowest));
  RecordProperty("planted_foot_worst_mm", std::to_string(1000 * worst_planted));
  RecordProperty("lowest_mm", std::to_string(1000 * lowest));
  EXPECT_GT(upright_frames, 750);
  EXPECT_LT(worst_lowest, 0.03);
  EXPECT_LT(worst_planted, 0.06);
  EXPECT_GT(lowest, -0.03);  // no foot joint 3 cm under its rest height
  EXPECT_GT(lowest_z, 0.0);  // joints never below the floor
}

// Knees flex forward: a bent knee sits in front of the hip-ankle line.
TEST_F(CmuWalkTest, KneesBendForward) {
  int bent = 0, forward = 0;
  for (size_t f = 0; f < poses_->size(); f += 3) {
    const Eigen::Vector3d facing =
        (Pos(f, "left_hip") - Pos(f, "right_hip")).cross(Eigen::Vector3d::UnitZ()).normalized();
    for (const char* side : {"left_", "right_"}) {
      const std::string s = side;
      const Eigen::Vector3d hip = Pos(f, s + "hip"), knee = Pos(f, s + "knee"),
                            ankle = Pos(f, s + "ankle");
      const double flexion = std::acos(
          std::clamp((knee - hip).normalized().dot((ankle - knee).normalized()), -1.0, 1.0));
      if (flexion < DegToRad(15.0)) continue;
      ++bent;
      const Eigen::Vector3d mid = 0.5 * (hip + ankle);
      if ((knee - mid).dot(facing) > 0.0) ++forward;
    }
  }
  EXPECT_GT(bent, 100);
  EXPECT_EQ(forward, bent);
}

// Retargeting adds no flips: a target joint never turns more between two frames
// than the BVH joint it follows (world rotations). Every joint but the wrists
// turns less than 30 deg per frame; the clip's right wrist itself jumps 65 deg
// in one frame (frames 235-238, a marker glitch in the data), which is passed on.
// The hinge projection twists shoulders and hips and drops forearm and shin twist,
// so only the other joints turn exactly as much as their BVH joints.
bool MovedByHingeProjection(const std::string& role) {
  for (const char* part : {"shoulder", "elbow", "hip", "knee"}) {
    if (role.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST_F(CmuWalkTest, NoFlipsBetweenFrames) {
  double max_change = 0.0, max_excess = 0.0;
  std::vector<Rigid3d> bvh_prev = BvhWorldFromJoint(*bvh_, 0);
  for (size_t f = 1; f < poses_->size(); ++f) {
    const std::vector<Rigid3d> bvh_now = BvhWorldFromJoint(*bvh_, static_cast<int>(f));
    for (const auto& [role, name] : options_->role_to_bvh_joint) {
      const int j = Role(role), b = bvh_->FindJoint(name);
      const double target_change =
          GeodesicAngleRad((*world_)[f - 1][j].rotation, (*world_)[f][j].rotation);
      const double bvh_change = GeodesicAngleRad(bvh_prev[b].rotation, bvh_now[b].rotation);
      if (!MovedByHingeProjection(role)) {
        max_excess = std::max(max_excess, target_change - bvh_change);
      }
      if (role.find("wrist") == std::string::npos) {
        max_change = std::max(max_change, target_change);
        max_change = std::max(max_change, GeodesicAngleRad((*poses_)[f - 1].local_rotations[j],
                                                           (*poses_)[f].local_rotations[j]));
      }
    }
    bvh_prev = bvh_now;
  }
  RecordProperty("max_rotation_change_per_frame_deg", std::to_string(RadToDeg(max_change)));
  EXPECT_LT(max_excess, 1e-9);
  EXPECT_LT(RadToDeg(max_change), 30.0);
}

// Without some joints (leaves only), parents re-indexed.
Skeleton WithoutRoles(const Skeleton& s, const std::set<std::string>& drop) {
  std::vector<Joint> joints;
  std::vector<int> new_index(s.num_joints(), -1);
  for (int i = 0; i < s.num_joints(); ++i) {
    if (drop.count(s.joint(i).role)) continue;
    Joint j = s.joint(i);
    if (j.parent >= 0) j.parent = new_index[j.parent];
    new_index[i] = static_cast<int>(joints.size());
    joints.push_back(j);
  }
  return Skeleton(joints);
}

// At the CMU rest pose (all channels zero: legs spread 20 deg, arms down) the
// target's bones take the CMU directions, but its feet stay flat: with toes the
// foot slope is the target's own, without toes the whole foot is as at rest.
TEST_F(CmuWalkTest, CmuRestPoseKeepsFeetFlat) {
  BvhMotion rest_clip = *bvh_;
  rest_clip.frames.assign(1, std::vector<double>(bvh_->num_channels(), 0.0));
  for (const bool toes : {true, false}) {
    const Skeleton target = toes ? *target_ : WithoutRoles(*target_, {"left_toe", "right_toe"});
    ASSERT_TRUE(target.Validate().ok());
    StatusOr<std::vector<SkeletonPose>> out = RetargetBvh(rest_clip, target, *options_);
    ASSERT_TRUE(out.ok()) << out.message();
    const std::vector<Rigid3d> w = target.WorldFromJoint(out->front());
    const std::vector<Rigid3d> rest = target.WorldFromJointRest();
    for (const char* side : {"left_", "right_"}) {
      const int ankle = target.FindRole(std::string(side) + "ankle");
      const int knee = target.FindRole(std::string(side) + "knee");
      // The shin is slanted like CMU's (about 20 deg from vertical) ...
      const Eigen::Vector3d shin = (w[ankle].translation - w[knee].translation).normalized();
      EXPECT_GT(RadToDeg(std::acos(-shin.z())), 15.0) << side;
      if (toes) {
        // ... but the foot keeps its rest slope (only its heading turns).
        const int toe = target.FindRole(std::string(side) + "toe");
        const Eigen::Vector3d foot = w[toe].translation - w[ankle].translation;
        const Eigen::Vector3d foot_rest = rest[toe].translation - rest[ankle].translation;
        EXPECT_NEAR(foot.z(), foot_rest.z(), 1e-9) << side;
      } else {
        // ... but the foot is as at rest.
        EXPECT_LT(GeodesicAngleRad(w[ankle].rotation, rest[ankle].rotation), 1e-9) << side;
      }
    }
  }
}

TEST_F(CmuWalkTest, ResamplesAndSelectsFrames) {
  RetargetOptions o = *options_;
  o.target_fps = 30.0;
  o.first_frame = 100;
  o.num_frames = 60;
  o.horizontal_placement = HorizontalPlacement::kKeepBvh;
  o.place_on_ground = false;
  RetargetSummary s;
  StatusOr<std::vector<SkeletonPose>> out = RetargetBvh(*bvh_, *target_, o, &s);
  ASSERT_TRUE(out.ok()) << out.message();
  ASSERT_EQ(out->size(), 60u);
  EXPECT_EQ(s.fps, 30.0);
  RetargetOptions full = o;
  full.target_fps = 0.0;
  full.first_frame = 0;
  full.num_frames = -1;
  StatusOr<std::vector<SkeletonPose>> all = RetargetBvh(*bvh_, *target_, full);
  ASSERT_TRUE(all.ok());
  for (int k = 0; k < 60; k += 7) {
    const SkeletonPose& a = (*out)[k];
    const SkeletonPose& b = (*all)[100 + 4 * k];  // 120 fps / 30 fps
    EXPECT_LT((a.root_translation - b.root_translation).norm(), 2e-3) << k;
    for (int j = 0; j < target_->num_joints(); ++j) {
      EXPECT_LT(GeodesicAngleRad(a.local_rotations[j], b.local_rotations[j]), DegToRad(0.5));
    }
  }
  o.num_frames = -1;
  StatusOr<std::vector<SkeletonPose>> rest_of_clip = RetargetBvh(*bvh_, *target_, o, &s);
  ASSERT_TRUE(rest_of_clip.ok());
  EXPECT_EQ(rest_of_clip->size(), 224u);  // floor(893 / 120 * 30) + 1
  o.num_frames = 300;
  EXPECT_THAT(RetargetBvh(*bvh_, *target_, o).message(),
              HasSubstr("300 frames asked from frame 100, but the clip holds 224"));
}

}  // namespace
}  // namespace sfsat
