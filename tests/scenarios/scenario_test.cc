#include "scenarios/scenario/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/geometry/rotation.h"
#include "core/skeleton/hinge_axis.h"
#include "core/skeleton/pose_builder.h"
#include "tests/testing/test_humanoid.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::JointPositions;
using testing::MakeTestHumanoid;

struct LibraryEntry {
  const char* name;
  int num_frames;
};
const std::vector<LibraryEntry>& Library() {
  static const std::vector<LibraryEntry> kLibrary = {
      {"calib_left_shoulder", 40},
      {"calib_right_shoulder", 40},
      {"calib_left_elbow", 40},
      {"calib_right_elbow", 40},
      {"calib_left_hip", 40},
      {"calib_right_hip", 40},
      {"calib_left_knee", 40},
      {"calib_right_knee", 40},
      {"calib_waist", 40},
      {"turntable", 30},
      {"kick", 60},
      {"punch", 72},
      {"stillmarch", 158},
      {"aerobics", 110},
      {"kungfu", 200},
      {"throw", 155},
      {"stepflex", 90},
      {"slowdance", 270},
      {"ci/kick_small", 8},
      {"ci/punch_small", 8},
      {"ci/turntable_small", 30},
      {"ci/calib_left_elbow_small", 12},
      {"calib_right_elbow_sway", 40},
  };
  return kLibrary;
}

fs::path TmpDir(const std::string& name) {
  const fs::path dir = fs::path(SFSAT_TEST_TMP_DIR) / "scenario" / name;
  fs::create_directories(dir);
  return dir;
}

std::string WriteFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

class LibraryScenarioTest : public ::testing::TestWithParam<LibraryEntry> {};

TEST_P(LibraryScenarioTest, ParsesAndGeneratesTheRightFrameCount) {
  const LibraryEntry entry = GetParam();
  auto path = ResolveScenario(entry.name);
  ASSERT_TRUE(path.ok()) << path.message();
  auto spec = ReadScenario(*path);
  ASSERT_TRUE(spec.ok()) << spec.message();
  EXPECT_EQ(spec->num_frames, entry.num_frames);
  EXPECT_EQ(spec->noise_profile, "clean");
  EXPECT_EQ(spec->avatar.source, "builtin:default");
  const bool ci = std::string(entry.name).rfind("ci/", 0) == 0;
  EXPECT_EQ(spec->rig.num_cameras, ci ? 4 : 8);
  EXPECT_EQ(spec->rig.width, ci ? 160 : 640);
  EXPECT_EQ(spec->rig.height, ci ? 120 : 480);
  const Skeleton skeleton = MakeTestHumanoid();
  auto poses = GenerateMotion(*spec, skeleton);
  ASSERT_TRUE(poses.ok()) << poses.message();
  ASSERT_EQ(static_cast<int>(poses->size()), entry.num_frames);
  for (const SkeletonPose& p : *poses) ASSERT_EQ(p.local_rotations.size(), 21u);
  // The effective configuration is complete enough to re-run.
  const nlohmann::json j = ScenarioToJson(*spec);
  EXPECT_EQ(j["num_frames"].get<int>(), entry.num_frames);
  EXPECT_EQ(j["rig"]["num_cameras"].get<int>(), spec->rig.num_cameras);
  EXPECT_EQ(j["motion"]["type"].get<std::string>(), spec->motion.type);
}

// Rough human plausibility of every library motion on the test humanoid.
TEST_P(LibraryScenarioTest, MotionIsHumanlyPlausible) {
  const LibraryEntry entry = GetParam();
  auto spec = ReadScenario(*ResolveScenario(entry.name));
  ASSERT_TRUE(spec.ok());
  const Skeleton skeleton = MakeTestHumanoid();
  auto poses = GenerateMotion(*spec, skeleton);
  ASSERT_TRUE(poses.ok());
  const auto rest = JointPositions(skeleton, SkeletonPose::Rest(skeleton.num_joints()));
  std::vector<Eigen::Vector3d> previous;
  for (size_t f = 0; f < poses->size(); ++f) {
    const SkeletonPose& pose = (*poses)[f];
    const auto deltas = RoleRotationsFromPose(skeleton, pose);
    // Hinges: only about their hinge axis (x of the hinge frame), elbows flex with +x
    // (0..150), knees with -x (0..150).
    for (const char* hinge : {"left_elbow", "right_elbow", "left_knee", "right_knee"}) {
      const int j = skeleton.FindRole(hinge);
      const Eigen::Quaterniond frame = RestHingeFrame(skeleton, j);
      const Eigen::Vector3d aa = AngleAxisFromQuaternion(frame.conjugate() * deltas.at(j) * frame);
      const double sign = std::string(hinge).find("elbow") != std::string::npos ? 1.0 : -1.0;
      EXPECT_LT(RadToDeg(std::hypot(aa.y(), aa.z())), 0.5)
          << entry.name << " " << hinge << " " << f;
      EXPECT_GE(RadToDeg(sign * aa.x()), -1.0) << entry.name << " " << hinge << " frame " << f;
      EXPECT_LE(RadToDeg(sign * aa.x()), 150.0) << entry.name << " " << hinge << " frame " << f;
    }
    // Other joints within a generous range of motion (deg from rest).
    for (const auto& [role, limit] :
         std::vector<std::pair<const char*, double>>{{"left_shoulder", 170},
                                                     {"right_shoulder", 170},
                                                     {"left_hip", 110},
                                                     {"right_hip", 110},
                                                     {"spine", 60},
                                                     {"chest", 45},
                                                     {"neck", 45},
                                                     {"left_ankle", 45},
                                                     {"right_ankle", 45}}) {
      const double a = RadToDeg(
          deltas.at(skeleton.FindRole(role)).angularDistance(Eigen::Quaterniond::Identity()));
      EXPECT_LE(a, limit) << entry.name << " " << role << " frame " << f;
    }
    // Feet do not go through the floor (much).
    const auto p = JointPositions(skeleton, pose);
    for (const char* foot : {"left_ankle", "right_ankle", "left_toe", "right_toe"}) {
      const int j = skeleton.FindRole(foot);
      EXPECT_GT(p[j].z(), rest[j].z() - 0.03)
          << entry.name << " " << foot << " frame " << f << " z " << p[j].z();
    }
    // No joint jumps: at 30 fps a wrist or foot moves at most ~8 m/s.
    if (!previous.empty()) {
      for (size_t j = 0; j < p.size(); ++j) {
        EXPECT_LT((p[j] - previous[j]).norm() * spec->fps, 8.0)
            << entry.name << " joint " << skeleton.joint(j).role << " frame " << f;
      }
    }
    previous = p;
  }
  // Sequences start at the reference (rest) pose; the knee exercises hold the hip
  // flexed from frame 0 (documented).
  if (std::string(entry.name).find("knee") != std::string::npos) return;
  const auto p0 = JointPositions(skeleton, poses->front());
  for (size_t j = 0; j < p0.size(); ++j) EXPECT_LT((p0[j] - rest[j]).norm(), 1e-6) << entry.name;
}

INSTANTIATE_TEST_SUITE_P(Library, LibraryScenarioTest, ::testing::ValuesIn(Library()),
                         [](const ::testing::TestParamInfo<LibraryEntry>& info) {
                           std::string n = info.param.name;
                           for (char& c : n) c = (c == '/') ? '_' : c;
                           return n;
                         });

// Positions in the pelvis frame (facing +Y at rest) so that whole-body turns cancel.
std::vector<Eigen::Vector3d> BodyFramePositions(const Skeleton& skeleton,
                                                const SkeletonPose& pose) {
  const auto world = skeleton.WorldFromJoint(pose);
  const auto rest = skeleton.WorldFromJointRest();
  const Eigen::Quaterniond turn = world[0].rotation * rest[0].rotation.conjugate();
  std::vector<Eigen::Vector3d> out;
  for (const Rigid3d& t : world)
    out.push_back(turn.conjugate() * (t.translation - world[0].translation));
  return out;
}

std::vector<SkeletonPose> LibraryPoses(const std::string& name, const Skeleton& skeleton) {
  auto spec = ReadScenario(*ResolveScenario(name));
  EXPECT_TRUE(spec.ok()) << spec.message();
  auto poses = GenerateMotion(*spec, skeleton);
  EXPECT_TRUE(poses.ok()) << poses.message();
  return poses.ok() ? *poses : std::vector<SkeletonPose>{};
}

TEST(ScenarioLibraryTest, HardCasesOfThePaperArePresent) {
  const Skeleton skeleton = MakeTestHumanoid();
  const int la = skeleton.FindRole("left_ankle"), ra = skeleton.FindRole("right_ankle");
  // Legs crossing: the ankles swap sides (in the body frame) in kungfu and slowdance.
  for (const char* name : {"kungfu", "slowdance"}) {
    int crossed = 0;
    for (const SkeletonPose& pose : LibraryPoses(name, skeleton)) {
      const auto p = BodyFramePositions(skeleton, pose);
      crossed += p[la].x() > p[ra].x() + 0.02;
    }
    EXPECT_GE(crossed, 5) << name << ": legs never cross";
  }
  // An arm against the torso: a wrist close to the trunk's axis, in front of it.
  const int chest = skeleton.FindRole("chest"), spine = skeleton.FindRole("spine");
  for (const char* name : {"punch", "throw"}) {
    double closest = 1e9;
    for (const SkeletonPose& pose : LibraryPoses(name, skeleton)) {
      const auto p = BodyFramePositions(skeleton, pose);
      for (int w : {skeleton.FindRole("left_wrist"), skeleton.FindRole("right_wrist")}) {
        const Eigen::Vector3d axis = (p[chest] - p[spine]).normalized();
        const Eigen::Vector3d d = p[w] - p[spine];
        const Eigen::Vector3d radial = d - d.dot(axis) * axis;
        closest = std::min(closest, radial.norm());
      }
    }
    // The shoulders are 0.18 m off the trunk axis; a wrist within 0.24 m of it is at
    // the belly of an avatar whose trunk is about 0.15 m in radius.
    EXPECT_LT(closest, 0.24) << name << ": no wrist comes against the torso";
  }
  // A straight arm rolling about its own axis (aerobics): the upper arm keeps its
  // direction (within 15 deg: the roll is about the vertical of the slightly abducted
  // rest arm) while its roll changes by >= 90 deg.
  {
    const auto poses = LibraryPoses("aerobics", skeleton);
    const int ls = skeleton.FindRole("left_shoulder"), le = skeleton.FindRole("left_elbow");
    double best_roll_deg = 0;
    for (size_t a = 0; a < poses.size(); ++a) {
      for (size_t b = a + 1; b < poses.size(); ++b) {
        const auto da = RoleRotationsFromPose(skeleton, poses[a]);
        const auto db = RoleRotationsFromPose(skeleton, poses[b]);
        const auto pa = JointPositions(skeleton, poses[a]);
        const auto pb = JointPositions(skeleton, poses[b]);
        const Eigen::Vector3d ba = (pa[le] - pa[ls]).normalized(),
                              bb = (pb[le] - pb[ls]).normalized();
        if (RadToDeg(std::acos(std::min(1.0, ba.dot(bb)))) > 15.0) continue;
        best_roll_deg = std::max(best_roll_deg, RadToDeg(da.at(ls).angularDistance(db.at(ls))));
      }
    }
    EXPECT_GE(best_roll_deg, 90.0);
  }
  // Step-flex bends at the waist (spine role).
  {
    double max_spine = 0;
    for (const SkeletonPose& pose : LibraryPoses("stepflex", skeleton)) {
      const auto d = RoleRotationsFromPose(skeleton, pose);
      max_spine = std::max(
          max_spine, RadToDeg(AngleAxisFromQuaternion(d.at(skeleton.FindRole("spine"))).norm()));
    }
    EXPECT_GE(max_spine, 30.0);
  }
}

TEST(ScenarioTest, BvhScenarioUsesTheSharedDataToken) {
  auto spec = ReadScenario(*ResolveScenario("walk_cmu"));
  ASSERT_TRUE(spec.ok()) << spec.message();
  EXPECT_EQ(spec->motion.type, "bvh");
  EXPECT_THAT(spec->motion.path, HasSubstr("mocap/cmu_131_01_start_walk_stop.bvh"));
  EXPECT_THAT(spec->motion.path, ::testing::Not(HasSubstr("${")));
  EXPECT_TRUE(fs::path(spec->motion.retarget_map).is_absolute());
  EXPECT_TRUE(fs::exists(spec->motion.retarget_map)) << spec->motion.retarget_map;
  ASSERT_TRUE(fs::exists(spec->motion.path))
      << "third-party test data missing: " << spec->motion.path;
  auto poses = GenerateMotion(*spec, MakeTestHumanoid());
  ASSERT_TRUE(poses.ok()) << poses.message();
  EXPECT_EQ(static_cast<int>(poses->size()), spec->num_frames);
}

TEST(ScenarioTest, InlineKeyframesRelativePathsAndJson) {
  const fs::path dir = TmpDir("inline");
  WriteFile(dir / "moves" / "wave.yaml",
            "keyframes:\n  - time_s: 0\n  - time_s: 0.2\n    rotations_deg: {right_shoulder: [0, "
            "-90, 0]}\n");
  const std::string from_file = WriteFile(dir / "a.yaml", R"(
name: wave
motion: {type: keyframes, path: moves/wave.yaml}
num_frames: 10
fps: 25
seed: 42
noise_profile: realistic
lighting: {ambient: 0.3}
)");
  auto a = ReadScenario(from_file);
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_EQ(a->motion.path, (dir / "moves" / "wave.yaml").lexically_normal().string());
  EXPECT_EQ(a->seed, 42u);
  EXPECT_EQ(a->noise_profile, "realistic");
  EXPECT_DOUBLE_EQ(a->lighting.at("ambient"), 0.3);
  EXPECT_EQ(a->rig.num_cameras, 8);  // default rig
  const std::string inline_file = WriteFile(dir / "b.yaml", R"(
motion:
  type: keyframes
  script:
    keyframes:
      - frame: 0
      - frame: 5
        rotations_deg: {left_knee: [-45, 0, 0]}
num_frames: 6
avatar: {source: builtin:plain}
rig: {num_cameras: 3, width: 200, height: 100}
)");
  auto b = ReadScenario(inline_file);
  ASSERT_TRUE(b.ok()) << b.message();
  EXPECT_EQ(b->name, "b");
  EXPECT_EQ(b->avatar.source, "builtin:plain");
  EXPECT_EQ(b->rig.num_cameras, 3);
  const Skeleton skeleton = MakeTestHumanoid();
  auto poses = GenerateMotion(*b, skeleton);
  ASSERT_TRUE(poses.ok());
  const auto d = RoleRotationsFromPose(skeleton, poses->back());
  EXPECT_NEAR(
      RadToDeg(
          d.at(skeleton.FindRole("left_knee")).angularDistance(Eigen::Quaterniond::Identity())),
      45.0, 1e-9);
  const nlohmann::json j = ScenarioToJson(*b);
  EXPECT_EQ(j["rig"]["width"].get<int>(), 200);
  EXPECT_EQ(j["motion"]["script"]["keyframes"].size(), 2u);
}

TEST(ScenarioTest, OverridesForQuickRuns) {
  auto spec = ReadScenario(*ResolveScenario("kick"));
  ASSERT_TRUE(spec.ok());
  ScenarioOverrides o;
  EXPECT_TRUE(o.empty());
  o.num_frames = 8;
  o.num_cameras = 4;
  ASSERT_TRUE(ParseImageSize("160x120", &o.width.emplace(), &o.height.emplace()).ok());
  ASSERT_TRUE(ApplyOverrides(o, &*spec).ok());
  EXPECT_EQ(spec->num_frames, 8);
  EXPECT_EQ(spec->rig.num_cameras, 4);
  EXPECT_EQ(spec->rig.width, 160);
  EXPECT_EQ(spec->rig.height, 120);
  auto poses = GenerateMotion(*spec, MakeTestHumanoid());
  ASSERT_TRUE(poses.ok());
  EXPECT_EQ(poses->size(), 8u);
  int w = 0, h = 0;
  EXPECT_THAT(ParseImageSize("160by120", &w, &h).message(), HasSubstr("WIDTHxHEIGHT"));
  EXPECT_FALSE(ParseImageSize("0x10", &w, &h).ok());
  ScenarioOverrides bad;
  bad.noise_profile = "foggy";
  EXPECT_THAT(ApplyOverrides(bad, &*spec).message(), HasSubstr("unknown noise profile 'foggy'"));
  ScenarioOverrides frames;
  frames.num_frames = 0;
  EXPECT_THAT(ApplyOverrides(frames, &*spec).message(), HasSubstr("frames"));
  ScenarioOverrides many_frames;
  many_frames.num_frames = 2147483647;
  EXPECT_THAT(ApplyOverrides(many_frames, &*spec).message(),
              HasSubstr("override frames: expected at most 108000 frames"));
  ScenarioOverrides many_cameras;
  many_cameras.num_cameras = 2000000000;
  EXPECT_THAT(ApplyOverrides(many_cameras, &*spec).message(),
              HasSubstr("override cameras: rig: num_cameras + num_overhead_cameras must be at "
                        "most 256, got 2000000000"));
  // A protocol scenario follows the frame override.
  auto protocol = ReadScenario(*ResolveScenario("calib_left_knee"));
  ASSERT_TRUE(protocol.ok());
  ScenarioOverrides twelve;
  twelve.num_frames = 12;
  ASSERT_TRUE(ApplyOverrides(twelve, &*protocol).ok());
  auto p = GenerateMotion(*protocol, MakeTestHumanoid());
  ASSERT_TRUE(p.ok()) << p.message();
  EXPECT_EQ(p->size(), 12u);
}

TEST(ScenarioTest, HostileScenariosNameFileAndKey) {
  const fs::path dir = TmpDir("hostile");
  struct Case {
    const char* file;
    const char* text;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"malformed.yaml", "name: [unclosed\nnum_frames: 3\n", {"malformed.yaml", "malformed YAML"}},
      {"twice.yaml",
       "num_frames: 3\nmotion: {type: protocol, exercise: turntable}\nnum_frames: 60\n",
       {"twice.yaml: line 3: key 'num_frames' is given twice (first at line 1)"}},
      {"no_motion.yaml", "name: x\nnum_frames: 3\n", {"no_motion.yaml", "motion", "missing key"}},
      {"no_frames.yaml",
       "motion: {type: protocol, exercise: turntable}\n",
       {"no_frames.yaml", "num_frames", "missing key"}},
      {"noise.yaml",
       "motion: {type: protocol, exercise: turntable}\nnum_frames: 3\nnoise_profile: foggy\n",
       {"noise.yaml", "noise_profile", "line 3", "unknown noise profile 'foggy'"}},
      {"type.yaml",
       "motion: {type: dance}\nnum_frames: 3\n",
       {"type.yaml", "motion.type", "unknown motion type 'dance'"}},
      {"unknown_key.yaml",
       "motion: {type: protocol, exercise: turntable}\nnum_frames: 3\nfsp: 30\n",
       {"unknown_key.yaml", "fsp", "unknown key"}},
      {"exercise.yaml",
       "motion: {type: protocol, exercise: calib_neck}\nnum_frames: 3\n",
       {"exercise.yaml", "motion.exercise", "unknown exercise 'calib_neck'"}},
      {"rig.yaml",
       "motion: {type: protocol, exercise: turntable}\nnum_frames: 3\nrig: {num_cameras: 0}\n",
       {"rig.yaml", "rig", "num_cameras"}},
      {"rig_type.yaml",
       "motion: {type: protocol, exercise: turntable}\nnum_frames: 3\nrig: {width: wide}\n",
       {"rig_type.yaml", "rig.width", "expected an integer"}},
      {"script.yaml",
       "motion: {type: keyframes, path: nowhere.yaml}\nnum_frames: 3\n",
       {"script.yaml", "motion.path", "script not usable"}},
      {"inline_bad.yaml",
       "motion: {type: keyframes, script: {keyframes: [{time_s: 0, rotations_deg: {elbow: "
       "[1,2,3]}}]}}\n"
       "num_frames: 3\n",
       {"inline_bad.yaml", "motion.script.keyframes[0].rotations_deg.elbow", "unknown role"}},
      {"avatar.yaml",
       "avatar: {source: builtin:robot}\nmotion: {type: protocol, exercise: "
       "turntable}\nnum_frames: 3\n",
       {"avatar.yaml", "avatar.source", "unknown builtin avatar"}},
      {"glb.yaml",
       "avatar: {source: missing.glb, role_map: roles.yaml}\nmotion: {type: protocol, exercise: "
       "turntable}\nnum_frames: 3\n",
       {"glb.yaml", "avatar.source", "not found"}},
      {"bvh.yaml",
       "motion: {type: bvh, path: x.bvh}\nnum_frames: 3\n",
       {"bvh.yaml", "motion.retarget_map", "missing key"}},
      {"frames.yaml",
       "motion: {type: protocol, exercise: turntable}\nnum_frames: -2\n",
       {"frames.yaml", "num_frames", "at least 1"}},
      {"many_frames.yaml",
       "motion: {type: protocol, exercise: turntable}\nnum_frames: 2147483647\n",
       {"many_frames.yaml", "num_frames", "expected at most 108000 frames, got 2147483647"}},
      {"many_cameras.yaml",
       "motion: {type: protocol, exercise: turntable}\nnum_frames: 3\n"
       "rig: {num_cameras: 2000000000}\n",
       {"many_cameras.yaml", "rig",
        "num_cameras + num_overhead_cameras must be at most 256, got 2000000000"}},
      {"script_dir.yaml",
       "motion: {type: keyframes, path: .}\nnum_frames: 3\n",
       {"script_dir.yaml", "motion.path", "is a directory, expected a file"}},
  };
  for (const Case& c : cases) {
    const std::string path = WriteFile(dir / c.file, c.text);
    auto spec = ReadScenario(path);
    ASSERT_FALSE(spec.ok()) << c.file;
    for (const std::string& e : c.expected) EXPECT_THAT(spec.message(), HasSubstr(e)) << c.file;
  }
  // Nesting beyond the YAML parser's depth limit is named as such.
  const std::string deep = WriteFile(
      dir / "deep.yaml", "name: " + std::string(100000, '[') + std::string(100000, ']') + "\n");
  EXPECT_THAT(ReadScenario(deep).message(),
              ::testing::MatchesRegex(".*deep.yaml: malformed YAML at line 1, column [0-9]+: "
                                      "nested deeper than [0-9]+ levels"));
  auto missing = ReadScenario((dir / "absent.yaml").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.message(), HasSubstr("absent.yaml: cannot open file"));
  // A BVH scenario whose clip is absent fails at generation, naming the path.
  const std::string bvh =
      WriteFile(dir / "bvh_absent.yaml",
                "motion: {type: bvh, path: gone.bvh, retarget_map: m.yaml}\nnum_frames: 3\n");
  auto spec = ReadScenario(bvh);
  ASSERT_TRUE(spec.ok()) << spec.message();
  auto poses = GenerateMotion(*spec, MakeTestHumanoid());
  ASSERT_FALSE(poses.ok());
  EXPECT_THAT(poses.message(), HasSubstr("gone.bvh"));
  // A map whose rest frame is past the clip's end, or naming a joint the clip does
  // not have: the error names the map and the key.
  const std::string clip =
      std::string(SFSAT_SHARED_DATA_DIR) + "/mocap/cmu_131_01_start_walk_stop.bvh";
  WriteFile(dir / "late_rest.yaml", "rest_pose: 5000\njoints: {pelvis: Hips}\n");
  WriteFile(dir / "bad_joint.yaml", "joints: {pelvis: Hips, left_knee: LeftKnie}\n");
  for (const auto& [map, expected] : std::vector<std::pair<std::string, std::string>>{
           {"late_rest.yaml", "rest_pose: frame 5000 is past the clip's 994 frames"},
           {"bad_joint.yaml",
            "role 'left_knee' maps to BVH joint 'LeftKnie', which the BVH "
            "does not have"}}) {
    const std::string scenario =
        WriteFile(dir / ("bvh_" + map), "motion: {type: bvh, path: " + clip +
                                            ", retarget_map: " + map + "}\nnum_frames: 3\n");
    auto bad = ReadScenario(scenario);
    ASSERT_TRUE(bad.ok()) << bad.message();
    auto generated = GenerateMotion(*bad, MakeTestHumanoid());
    ASSERT_FALSE(generated.ok());
    EXPECT_THAT(generated.message(), HasSubstr("retarget map " + (dir / map).string()));
    EXPECT_THAT(generated.message(), HasSubstr(expected));
  }
}

TEST(ScenarioTest, ResolveNamesAndPaths) {
  auto kick = ResolveScenario("kick");
  ASSERT_TRUE(kick.ok());
  EXPECT_EQ(*kick, (fs::path(ScenarioLibraryDir()) / "kick.yaml").lexically_normal().string());
  EXPECT_TRUE(ResolveScenario("ci/kick_small").ok());
  EXPECT_TRUE(ResolveScenario(*kick).ok());  // a path as is
  auto none = ResolveScenario("moonwalk");
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.message(), HasSubstr("scenario 'moonwalk' not found"));
  EXPECT_THAT(none.message(), HasSubstr("library/moonwalk.yaml"));
  EXPECT_EQ(ResolveScenarioPath("${SHARED_DATA}/x.bvh", "/base"), SharedDataDir() + "/x.bvh");
  EXPECT_EQ(ResolveScenarioPath("a/../b.yaml", "/base/dir"), "/base/dir/b.yaml");
  EXPECT_EQ(ResolveScenarioPath("/abs/c.yaml", "/base"), "/abs/c.yaml");
}

TEST(SuiteTest, LibrarySuites) {
  auto path = ResolveSuite("default");
  ASSERT_TRUE(path.ok()) << path.message();
  auto suite = ReadSuite(*path);
  ASSERT_TRUE(suite.ok()) << suite.message();
  EXPECT_EQ(suite->name, "default");
  ASSERT_EQ(suite->modeling.size(), 10u);  // 8 exercises, the waist, the turntable
  EXPECT_EQ(suite->motions.size(), 12u);   // 8 keyframed motions, 4 motion capture clips
  EXPECT_EQ(suite->scenario_paths.size(), 22u);
  EXPECT_THAT(suite->modeling.back(), HasSubstr("turntable.yaml"));
  EXPECT_TRUE(suite->ablations.count("no_backward"));
  for (const std::string& s : suite->scenario_paths) EXPECT_TRUE(ReadScenario(s).ok()) << s;

  auto demo = ReadSuite(*ResolveSuite("demo"));
  ASSERT_TRUE(demo.ok()) << demo.message();
  ASSERT_EQ(demo->motions.size(), 1u);
  EXPECT_THAT(demo->motions[0], HasSubstr("kick.yaml"));
  EXPECT_EQ(demo->overrides.width.value_or(0), 320);
  EXPECT_EQ(demo->overrides.height.value_or(0), 240);
  auto demo_kick = ReadScenario(demo->motions[0]);
  ASSERT_TRUE(demo_kick.ok());
  ASSERT_TRUE(ApplyOverrides(demo->overrides, &*demo_kick).ok());
  EXPECT_EQ(demo_kick->num_frames, 60);
  EXPECT_EQ(demo_kick->rig.num_cameras, 8);

  auto ci = ReadSuite(*ResolveSuite("ci"));
  ASSERT_TRUE(ci.ok()) << ci.message();
  EXPECT_EQ(ci->scenario_paths.size(), 4u);
  const nlohmann::json j = SuiteToJson(*ci);
  EXPECT_EQ(j["motions"].size(), 2u);
}

TEST(SuiteTest, HostileSuites) {
  const fs::path dir = TmpDir("suites");
  WriteFile(dir / "mine.yaml", "motion: {type: protocol, exercise: turntable}\nnum_frames: 3\n");
  auto local =
      ReadSuite(WriteFile(dir / "ok_suite.yaml", "modeling: [mine.yaml]\nmotions: [kick]\n"));
  ASSERT_TRUE(local.ok()) << local.message();
  EXPECT_EQ(local->modeling[0], (dir / "mine.yaml").lexically_normal().string());
  struct Case {
    const char* file;
    const char* text;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"s1.yaml", "motions: [kick, moonwalk]\n", {"s1.yaml", "motions[1]", "moonwalk"}},
      {"s2.yaml", "name: empty\n", {"s2.yaml", "modeling", "motions"}},
      {"s3.yaml",
       "motions: [kick]\nruns: [render, dance]\n",
       {"s3.yaml", "runs[1]", "unknown run step"}},
      {"s4.yaml", "motions: [kick]\noverrides: {width: 3}\n", {"s4.yaml", "overrides", "both"}},
      {"s5.yaml", "motions: kick\n", {"s5.yaml", "motions", "sequence of strings"}},
      {"s6.yaml", "motions: [kick]\nextra: 1\n", {"s6.yaml", "extra", "unknown key"}},
  };
  for (const Case& c : cases) {
    auto suite = ReadSuite(WriteFile(dir / c.file, c.text));
    ASSERT_FALSE(suite.ok()) << c.file;
    for (const std::string& e : c.expected) EXPECT_THAT(suite.message(), HasSubstr(e)) << c.file;
  }
}

}  // namespace
}  // namespace sfsat
