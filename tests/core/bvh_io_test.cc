// Tests of core/io/bvh.h: the CMU clip, hostile inputs with checked messages,
// write/read round trips, Euler decomposition and the export of sfsat skeleton
// motion (FK of the re-read BVH against Skeleton::WorldFromJoint).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "core/geometry/rotation.h"
#include "core/io/bvh.h"

namespace sfsat {
namespace {

using ::testing::HasSubstr;

std::string TmpDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/bvh_io_test/" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

std::string CmuPath() {
  return std::string(SFSAT_SHARED_DATA_DIR) + "/mocap/cmu_131_01_start_walk_stop.bvh";
}

// A small hierarchy with mixed channel orders and counts, two End Sites.
const char* kSmallBvh =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    "  JOINT Spine\n"
    "  {\n"
    "    OFFSET 0 1 0\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 1 0\n"
    "    }\n"
    "  }\n"
    "  JOINT Leg\n"
    "  {\n"
    "    OFFSET 1 -1 0\n"
    "    CHANNELS 4 Yposition Xrotation Yrotation Zrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 -2 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.04\n"
    "1 2 3 10 20 30 40 50 60 0.5 70 80 90\n"
    "-1 -2 -3 -10 -20 -30 -40 -50 -60 -0.5 -70 -80 -90\n";

TEST(BvhReadTest, ParsesSmallHierarchy) {
  StatusOr<BvhMotion> m = ParseBvh(kSmallBvh, "small.bvh");
  ASSERT_TRUE(m.ok()) << m.message();
  ASSERT_EQ(m->joints.size(), 5u);
  EXPECT_EQ(m->joints[0].name, "Hips");
  EXPECT_EQ(m->joints[1].name, "Spine");
  EXPECT_EQ(m->joints[2].name, "Spine_end_site");
  EXPECT_TRUE(m->joints[2].is_end_site);
  EXPECT_EQ(m->joints[3].name, "Leg");
  EXPECT_EQ(m->joints[3].parent, 0);
  EXPECT_EQ(m->joints[4].parent, 3);
  EXPECT_EQ(m->num_channels(), 13);
  EXPECT_EQ(m->num_non_end_site_joints(), 3);
  EXPECT_EQ(m->joints[3].channels.size(), 4u);
  EXPECT_EQ(m->joints[3].channels[0], BvhChannel::kYposition);
  EXPECT_DOUBLE_EQ(m->frame_time_s, 0.04);
  ASSERT_EQ(m->num_frames(), 2);
  EXPECT_DOUBLE_EQ(m->frames[1][9], -0.5);
  EXPECT_EQ(m->ChannelOffsets(), (std::vector<int>{0, 6, 9, 9, 13}));
  // Leg's translation = offset + its Yposition channel.
  EXPECT_TRUE(BvhLocalTranslation(*m, 3, 0).isApprox(Eigen::Vector3d(1, -0.5, 0)));
  EXPECT_TRUE(BvhLocalTranslation(*m, 0, 1).isApprox(Eigen::Vector3d(-1, -2, -3)));
}

// Euler channels compose in file order: for "Zrotation Xrotation" R = Rz * Rx.
TEST(BvhReadTest, EulerChannelsComposeInFileOrder) {
  const double v[2] = {90.0, 90.0};
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Eigen::Quaterniond zx =
      BvhRotationFromChannels({BvhChannel::kZrotation, BvhChannel::kXrotation}, v);
  const Eigen::Quaterniond xz =
      BvhRotationFromChannels({BvhChannel::kXrotation, BvhChannel::kZrotation}, v);
  // Rz(90) Rx(90) (0,1,0) = Rz(90) (0,0,1) = (0,0,1).
  EXPECT_LT((zx * y - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  // Rx(90) Rz(90) (0,1,0) = Rx(90) (-1,0,0) = (-1,0,0).
  EXPECT_LT((xz * y - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
}

TEST(BvhReadTest, WorldFromJointChainsOffsetsAndRotations) {
  StatusOr<BvhMotion> m = ParseBvh(
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n"
      "JOINT B\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\nJOINT C\n{\nOFFSET 2 0 0\n"
      "CHANNELS 1 Zrotation\nEnd Site\n{\nOFFSET 1 0 0\n}\n}\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n5 0 0 90 -90\n",
      "chain.bvh");
  ASSERT_TRUE(m.ok()) << m.message();
  const std::vector<Rigid3d> w = BvhWorldFromJoint(*m, 0);
  // B turns +90 about z: C sits at (5,0,0) + Rz(90)(2,0,0) = (5,2,0); C turns back,
  // so its End Site is at (5,2,0) + (1,0,0).
  EXPECT_LT((w[2].translation - Eigen::Vector3d(5, 2, 0)).norm(), 1e-12);
  EXPECT_LT((w[3].translation - Eigen::Vector3d(6, 2, 0)).norm(), 1e-12);
  const std::vector<Rigid3d> rest = BvhWorldFromJoint(*m, -1);
  EXPECT_LT((rest[3].translation - Eigen::Vector3d(3, 0, 0)).norm(), 1e-12);
}

TEST(BvhReadTest, AcceptsCrLfBracesOnNameLineAndSpacedNames) {
  StatusOr<BvhMotion> m = ParseBvh(
      "HIERARCHY\r\nROOT My Root {\r\n OFFSET 0 0 0\r\n CHANNELS 3 Zrotation Xrotation "
      "Yrotation\r\n End Site\r\n {\r\n OFFSET 0 1 0\r\n }\r\n}\r\nMOTION\r\nFrames:\t1\r\n"
      "Frame Time:\t.5\r\n1 2 3",
      "crlf.bvh");
  ASSERT_TRUE(m.ok()) << m.message();
  EXPECT_EQ(m->joints[0].name, "My Root");
  EXPECT_EQ(m->num_frames(), 1);
  EXPECT_DOUBLE_EQ(m->frame_time_s, 0.5);
}

TEST(BvhReadTest, ReadsTheCmuClip) {
  ASSERT_TRUE(std::filesystem::exists(CmuPath())) << "third-party test data missing: " << CmuPath();
  StatusOr<BvhMotion> m = ReadBvh(CmuPath());
  ASSERT_TRUE(m.ok()) << m.message();
  // "31 joints" of the CMU skeleton are the joints with channels; the file also
  // has 7 End Sites (2 toes, head, 2 fingers, 2 thumbs).
  EXPECT_EQ(m->num_non_end_site_joints(), 31);
  EXPECT_EQ(m->joints.size(), 38u);
  EXPECT_EQ(m->num_channels(), 6 + 30 * 3);
  EXPECT_EQ(m->num_frames(), 994);
  EXPECT_NEAR(m->frame_time_s, 0.0083333, 1e-12);
  EXPECT_NEAR(1.0 / m->frame_time_s, 120.0, 0.01);
  EXPECT_EQ(m->joints[0].name, "Hips");
  EXPECT_EQ(m->joints[0].channels,
            (std::vector<BvhChannel>{BvhChannel::kXposition, BvhChannel::kYposition,
                                     BvhChannel::kZposition, BvhChannel::kZrotation,
                                     BvhChannel::kYrotation, BvhChannel::kXrotation}));
  const int shoulder = m->FindJoint("LeftShoulder");
  ASSERT_GE(shoulder, 0);
  EXPECT_EQ(m->joints[shoulder].channels,
            (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kXrotation,
                                     BvhChannel::kYrotation}));
  EXPECT_TRUE(
      m->joints[m->FindJoint("LeftKnee")].offset.isApprox(Eigen::Vector3d(2.49329, -6.85026, 0.0)));
  EXPECT_DOUBLE_EQ(m->frames[0][0], 5.23);
  EXPECT_DOUBLE_EQ(m->frames[0][1], 16.9002);
  for (const char* name :
       {"Hips",       "LHipJoint",    "LeftHip",       "LeftKnee",   "LeftAnkle",  "LeftToe",
        "lowerback",  "Chest",        "Chest2",        "lowerneck",  "Neck",       "Head",
        "LeftCollar", "LeftShoulder", "LeftElbow",     "LeftWrist",  "lhand",      "LFingers",
        "LThumb",     "RightCollar",  "RightShoulder", "RightElbow", "RightWrist", "rhand",
        "RFingers",   "RThumb",       "RHipJoint",     "RightHip",   "RightKnee",  "RightAnkle",
        "RightToe"}) {
    EXPECT_GE(m->FindJoint(name), 0) << name;
  }
}

// --- Hostile inputs: each message names the file, the line and what was expected.
struct HostileCase {
  std::string name;
  std::string text;
  std::string expected;  // substring of the message
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

TEST(BvhReadTest, RejectsHostileInputsWithMessages) {
  const std::string good = kSmallBvh;
  const std::vector<HostileCase> cases = {
      {"missing HIERARCHY", Replace(good, "HIERARCHY\n", ""),
       "hostile.bvh:1: expected the keyword HIERARCHY at the start of the file, found 'ROOT'"},
      {"too few channel names",
       Replace(good, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Xrotation"),
       "hostile.bvh:10: CHANNELS 3 of joint 'Spine': expected 3 channel names (Xposition ... "
       "Zrotation), channel 3 is 'End'"},
      {"channel count out of range", Replace(good, "CHANNELS 3", "CHANNELS 7"),
       "hostile.bvh:9: CHANNELS of joint 'Spine': expected a channel count from 0 to 6, found '7'"},
      {"unknown channel",
       Replace(good, "Zrotation Xrotation Yrotation", "Zrotation Wrotation Yrotation"),
       "channel 2 is 'Wrotation'"},
      {"repeated channel",
       Replace(good, "Zrotation Xrotation Yrotation", "Zrotation Xrotation Xrotation"),
       "hostile.bvh:9: CHANNELS of joint 'Spine': channel 'Xrotation' is repeated"},
      {"truncated MOTION line", Replace(good, "-1 -2 -3 -10", "-1 -2 -3"),
       "hostile.bvh:29: frame 1: expected 13 values (one per channel), found 12"},
      {"too many values on a MOTION line", Replace(good, "80 90\n", "80 90 100\n"),
       "hostile.bvh:28: frame 0: expected 13 values (one per channel), found 14"},
      {"non-numeric frame value", Replace(good, "1 2 3 10", "1 2 x3 10"),
       "hostile.bvh:28: frame 0, value 3: expected a number, found 'x3'"},
      {"non-numeric offset", Replace(good, "OFFSET 1 -1 0", "OFFSET 1 -1 zero"),
       "hostile.bvh:17: OFFSET of joint 'Leg': expected 3 numbers, value 3 is 'zero'"},
      {"missing Frames:", Replace(good, "Frames: 2\n", ""),
       "hostile.bvh:26: expected 'Frames:' after MOTION, found 'Frame'"},
      {"bad frame count", Replace(good, "Frames: 2", "Frames: two"),
       "hostile.bvh:26: expected a non-negative integer frame count after 'Frames:', found 'two'"},
      {"bad frame time", Replace(good, "Frame Time: 0.04", "Frame Time: 0"),
       "expected a positive number of seconds after 'Frame Time:', found '0'"},
      {"missing MOTION", good.substr(0, good.find("MOTION")),
       "unexpected end of file (truncated?), expected MOTION after the hierarchy"},
      {"truncated hierarchy", good.substr(0, good.find("JOINT Leg")),
       "unexpected end of file (truncated?), expected '}' closing joint 'Hips'"},
      {"fewer frame lines than Frames:", Replace(good, "Frames: 2", "Frames: 3"),
       "unexpected end of file (truncated?): 'Frames: 3' but only 2 frame lines"},
      {"huge frame count", Replace(good, "Frames: 2", "Frames: 1000000000"),
       "unexpected end of file (truncated?): 'Frames: 1000000000' but only 2 frame lines"},
      {"frame count beyond 32 bits", Replace(good, "Frames: 2", "Frames: 4294967298"),
       "unexpected end of file (truncated?): 'Frames: 4294967298' but only 2 frame lines"},
      {"more frame lines than Frames:", Replace(good, "Frames: 2", "Frames: 1"),
       "hostile.bvh:29: more frame lines than 'Frames: 1'"},
      {"stray token in joint", Replace(good, "JOINT Leg", "JIONT Leg"),
       "hostile.bvh:15: expected JOINT, End Site or '}' in joint 'Hips', found 'JIONT'"},
      {"missing CHANNELS", Replace(good, "    CHANNELS 3 Zrotation Xrotation Yrotation\n", ""),
       "hostile.bvh:9: expected CHANNELS after the OFFSET of joint 'Spine', found 'End'"},
      {"second root", Replace(good, "MOTION", "ROOT Other\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION"),
       "a second ROOT: files with several root joints are not supported"},
  };
  for (const HostileCase& c : cases) {
    StatusOr<BvhMotion> m = ParseBvh(c.text, "hostile.bvh");
    ASSERT_FALSE(m.ok()) << c.name;
    EXPECT_THAT(m.message(), HasSubstr(c.expected)) << c.name;
  }
}

// A chain of `depth` joints, each the only child of the one before.
std::string NestedBvh(int depth) {
  std::string text = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n";
  for (int i = 1; i < depth; ++i) {
    text += "JOINT J" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  }
  for (int i = 0; i < depth; ++i) text += "}\n";
  return text + "MOTION\nFrames: 1\nFrame Time: 0.1\n5\n";
}

TEST(BvhReadTest, HierarchyDepthIsBounded) {
  StatusOr<BvhMotion> at_limit = ParseBvh(NestedBvh(kMaxBvhHierarchyDepth), "deep.bvh");
  ASSERT_TRUE(at_limit.ok()) << at_limit.message();
  EXPECT_EQ(static_cast<int>(at_limit->joints.size()), kMaxBvhHierarchyDepth);

  StatusOr<BvhMotion> over = ParseBvh(NestedBvh(kMaxBvhHierarchyDepth + 1), "deep.bvh");
  ASSERT_FALSE(over.ok());
  EXPECT_THAT(over.message(), HasSubstr("deep.bvh:"));
  EXPECT_THAT(over.message(), HasSubstr("the hierarchy is nested deeper than 256 joints"));

  StatusOr<BvhMotion> very_deep = ParseBvh(NestedBvh(10000), "deep.bvh");
  ASSERT_FALSE(very_deep.ok());
  EXPECT_THAT(very_deep.message(), HasSubstr("the hierarchy is nested deeper than 256 joints"));
}

TEST(BvhReadTest, MissingFileNamesThePath) {
  StatusOr<BvhMotion> m = ReadBvh("/nonexistent/dir/clip.bvh");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.message(), "/nonexistent/dir/clip.bvh: cannot open the BVH file");
}

TEST(BvhReadTest, TruncatedCmuFileFails) {
  ASSERT_TRUE(std::filesystem::exists(CmuPath())) << "third-party test data missing: " << CmuPath();
  std::ifstream in(CmuPath(), std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Cut in the middle of the last frame line.
  text.resize(text.size() - 200);
  StatusOr<BvhMotion> m = ParseBvh(text, "cut.bvh");
  ASSERT_FALSE(m.ok());
  EXPECT_THAT(m.message(), HasSubstr("cut.bvh:1181: frame 993: expected 96 values (one per "
                                     "channel), found"));
}

// --- Writer.
void ExpectSameMotion(const BvhMotion& a, const BvhMotion& b, double tol) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t i = 0; i < a.joints.size(); ++i) {
    EXPECT_EQ(a.joints[i].name, b.joints[i].name);
    EXPECT_EQ(a.joints[i].parent, b.joints[i].parent);
    EXPECT_EQ(a.joints[i].is_end_site, b.joints[i].is_end_site);
    EXPECT_EQ(a.joints[i].channels, b.joints[i].channels);
    EXPECT_LT((a.joints[i].offset - b.joints[i].offset).norm(), tol);
  }
  EXPECT_NEAR(a.frame_time_s, b.frame_time_s, 1e-12);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t f = 0; f < a.frames.size(); ++f) {
    ASSERT_EQ(a.frames[f].size(), b.frames[f].size());
    for (size_t k = 0; k < a.frames[f].size(); ++k)
      EXPECT_NEAR(a.frames[f][k], b.frames[f][k], tol);
  }
}

TEST(BvhWriteTest, RoundTripsSmallHierarchy) {
  StatusOr<BvhMotion> m = ParseBvh(kSmallBvh, "small.bvh");
  ASSERT_TRUE(m.ok()) << m.message();
  const std::string path = TmpDir("small") + "/small.bvh";
  ASSERT_TRUE(WriteBvh(path, *m).ok());
  StatusOr<BvhMotion> back = ReadBvh(path);
  ASSERT_TRUE(back.ok()) << back.message();
  ExpectSameMotion(*m, *back, 1e-12);
}

TEST(BvhWriteTest, RoundTripsTheCmuClip) {
  ASSERT_TRUE(std::filesystem::exists(CmuPath())) << "third-party test data missing: " << CmuPath();
  StatusOr<BvhMotion> m = ReadBvh(CmuPath());
  ASSERT_TRUE(m.ok()) << m.message();
  const std::string path = TmpDir("cmu") + "/cmu.bvh";
  ASSERT_TRUE(WriteBvh(path, *m).ok());
  StatusOr<BvhMotion> back = ReadBvh(path);
  ASSERT_TRUE(back.ok()) << back.message();
  ExpectSameMotion(*m, *back, 1e-9);
  for (int f : {0, 500, 993}) {
    const std::vector<Rigid3d> a = BvhWorldFromJoint(*m, f);
    const std::vector<Rigid3d> b = BvhWorldFromJoint(*back, f);
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_LT((a[i].translation - b[i].translation).norm(), 1e-9);
    }
  }
}

TEST(BvhWriteTest, RejectsBadMotions) {
  StatusOr<BvhMotion> m = ParseBvh(kSmallBvh, "small.bvh");
  ASSERT_TRUE(m.ok());
  BvhMotion short_frame = *m;
  short_frame.frames[1].pop_back();
  EXPECT_THAT(FormatBvh(short_frame).message(),
              HasSubstr("BVH frame 1 has 12 values, expected 13"));
  BvhMotion out_of_order = *m;
  // Leg's End Site listed under Spine's subtree: not depth-first.
  std::swap(out_of_order.joints[2], out_of_order.joints[3]);
  out_of_order.joints[4].parent = 2;
  EXPECT_THAT(FormatBvh(out_of_order).message(), HasSubstr("depth-first"));
  BvhMotion spaced = *m;
  spaced.joints[1].name = "Upper Spine";
  EXPECT_THAT(FormatBvh(spaced).message(), HasSubstr("without whitespace"));
  EXPECT_THAT(WriteBvh("/nonexistent/dir/x.bvh", *m).message(),
              HasSubstr("/nonexistent/dir/x.bvh: cannot open for writing"));
}

// --- Euler decomposition, all six Tait-Bryan orders.
TEST(BvhEulerTest, DecomposesEveryOrder) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& order : orders) {
    std::vector<Eigen::Vector3d> angles;
    for (int k = 0; k < 200; ++k) angles.emplace_back(3.1 * u(rng), 1.5 * u(rng), 3.1 * u(rng));
    angles.emplace_back(0.3, kPi / 2, -0.4);  // gimbal lock
    angles.emplace_back(-1.0, -kPi / 2, 0.7);
    for (const Eigen::Vector3d& a : angles) {
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(a[0], Eigen::Vector3d::Unit(order[0])) *
                                 Eigen::AngleAxisd(a[1], Eigen::Vector3d::Unit(order[1])) *
                                 Eigen::AngleAxisd(a[2], Eigen::Vector3d::Unit(order[2])))
                                    .toRotationMatrix();
      const Eigen::Vector3d e = EulerAnglesFromRotation(r, order);
      const Eigen::Matrix3d back = (Eigen::AngleAxisd(e[0], Eigen::Vector3d::Unit(order[0])) *
                                    Eigen::AngleAxisd(e[1], Eigen::Vector3d::Unit(order[1])) *
                                    Eigen::AngleAxisd(e[2], Eigen::Vector3d::Unit(order[2])))
                                       .toRotationMatrix();
      EXPECT_LT((back - r).norm(), 1e-9) << order[0] << order[1] << order[2];
      EXPECT_LE(std::abs(e[1]), kPi / 2 + 1e-12);
      if (std::abs(a[1]) < 1.4) {  // unique away from the lock
        EXPECT_LT((e - a).norm(), 1e-9);
      }
    }
  }
}

// --- Export of sfsat skeleton motion.

// A small humanoid-ish tree in an order that is parents-first but not depth-first,
// with random non-identity rest rotations (avatars from glTF have them).
Skeleton RotatedRestSkeleton(std::mt19937* rng) {
  struct Spec {
    const char* name;
    int parent;
    Eigen::Vector3d position;  // world, rest
  };
  const std::vector<Spec> specs = {
      {"pelvis", -1, {0.1, -0.2, 0.95}},   {"spine", 0, {0.1, -0.2, 1.15}},
      {"left_hip", 0, {0.0, -0.2, 0.9}},   {"right_hip", 0, {0.2, -0.2, 0.9}},
      {"head", 1, {0.1, -0.2, 1.6}},       {"left_knee", 2, {0.0, -0.2, 0.5}},
      {"right_knee", 3, {0.2, -0.2, 0.5}}, {"left_arm", 1, {-0.1, -0.2, 1.4}},
      {"left_hand", 7, {-0.4, -0.2, 1.2}},
  };
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Quaterniond> world_rot;
  std::vector<Joint> joints;
  for (const Spec& s : specs) {
    const Eigen::Quaterniond a =
        QuaternionFromAngleAxis(Eigen::Vector3d(u(*rng), u(*rng), u(*rng)) * 1.5);
    world_rot.push_back(a);
    Joint j;
    j.name = s.name;
    j.parent = s.parent;
    if (s.parent < 0) {
      j.parent_from_joint_rest = Rigid3d(a, s.position);
    } else {
      const Eigen::Quaterniond& ap = world_rot[s.parent];
      j.parent_from_joint_rest =
          Rigid3d(ap.conjugate() * a, ap.conjugate() * (s.position - specs[s.parent].position));
    }
    joints.push_back(j);
  }
  return Skeleton(joints);
}

TEST(SkeletonMotionToBvhTest, ReplaysTheSameWorldMotion) {
  std::mt19937 rng(11);
  const Skeleton skeleton = RotatedRestSkeleton(&rng);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<SkeletonPose> poses;
  for (int f = 0; f < 12; ++f) {
    SkeletonPose pose = SkeletonPose::Rest(skeleton.num_joints());
    for (auto& q : pose.local_rotations) {
      q = QuaternionFromAngleAxis(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1.2);
    }
    pose.root_translation = Eigen::Vector3d(u(rng), u(rng), 0.1 * u(rng));
    poses.push_back(pose);
  }
  poses.push_back(SkeletonPose::Rest(skeleton.num_joints()));
  StatusOr<BvhMotion> bvh = SkeletonMotionToBvh(skeleton, poses, 30.0);
  ASSERT_TRUE(bvh.ok()) << bvh.message();
  EXPECT_NEAR(bvh->frame_time_s, 1.0 / 30.0, 1e-15);
  const std::string path = TmpDir("export") + "/motion.bvh";
  ASSERT_TRUE(WriteBvh(path, *bvh).ok());
  StatusOr<BvhMotion> back = ReadBvh(path);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->num_non_end_site_joints(), skeleton.num_joints());
  EXPECT_EQ(back->num_frames(), static_cast<int>(poses.size()));
  // Root: 6 channels in the documented order, zero OFFSET; others ZXY rotations.
  EXPECT_EQ(back->joints[0].channels,
            (std::vector<BvhChannel>{BvhChannel::kXposition, BvhChannel::kYposition,
                                     BvhChannel::kZposition, BvhChannel::kZrotation,
                                     BvhChannel::kXrotation, BvhChannel::kYrotation}));
  EXPECT_EQ(back->joints[0].offset, Eigen::Vector3d::Zero());
  for (const BvhJoint& j : back->joints) {
    if (j.parent >= 0 && !j.is_end_site) {
      EXPECT_EQ(j.channels, (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kXrotation,
                                                     BvhChannel::kYrotation}));
    }
  }
  const Eigen::Matrix3d c = BvhYUpFromSfsatZUp();
  double max_error = 0.0;
  for (size_t f = 0; f < poses.size(); ++f) {
    const std::vector<Rigid3d> world = skeleton.WorldFromJoint(poses[f]);
    const std::vector<Rigid3d> bvh_world = BvhWorldFromJoint(*back, static_cast<int>(f));
    for (int i = 0; i < skeleton.num_joints(); ++i) {
      const int b = back->FindJoint(skeleton.joint(i).name);
      ASSERT_GE(b, 0);
      max_error = std::max(max_error, (bvh_world[b].translation - c * world[i].translation).norm());
    }
  }
  EXPECT_LT(max_error, 1e-6);
  // Metres: the BVH bone pelvis -> head chain has the skeleton's lengths.
  const int spine = back->FindJoint("spine");
  EXPECT_NEAR(back->joints[spine].offset.norm(), 0.2, 1e-9);
  // Y up: the spine goes up along +Y in the BVH.
  EXPECT_NEAR(back->joints[spine].offset.y(), 0.2, 1e-9);
  // The rest pose (last frame) has all-zero rotation channels: frames are
  // world-aligned at rest.
  for (size_t k = 3; k < back->frames.back().size(); ++k) {
    EXPECT_NEAR(back->frames.back()[k], 0.0, 1e-6);
  }
}

TEST(SkeletonMotionToBvhTest, UnwrapsEulerAnglesAcrossFrames) {
  Joint root;
  root.name = "root";
  Joint child;
  child.name = "child";
  child.parent = 0;
  child.parent_from_joint_rest.translation = Eigen::Vector3d(0, 0, 1);
  const Skeleton skeleton({root, child});
  std::vector<SkeletonPose> poses;
  for (int f = 0; f < 40; ++f) {  // a full spin about +Z in 10 degree steps
    SkeletonPose p = SkeletonPose::Rest(2);
    p.local_rotations[0] =
        Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(10.0 * f), Eigen::Vector3d::UnitZ()));
    poses.push_back(p);
  }
  StatusOr<BvhMotion> bvh = SkeletonMotionToBvh(skeleton, poses, 10.0);
  ASSERT_TRUE(bvh.ok()) << bvh.message();
  for (int f = 1; f < 40; ++f) {
    for (int k = 3; k < 6; ++k) {
      EXPECT_LT(std::abs(bvh->frames[f][k] - bvh->frames[f - 1][k]), 20.0) << f;
    }
  }
}

TEST(SkeletonMotionToBvhTest, RejectsBadInput) {
  Joint root;
  root.name = "root";
  const Skeleton skeleton({root});
  EXPECT_THAT(SkeletonMotionToBvh(skeleton, {SkeletonPose::Rest(1)}, 0.0).message(),
              HasSubstr("fps must be positive"));
  EXPECT_THAT(SkeletonMotionToBvh(skeleton, {SkeletonPose::Rest(2)}, 30.0).message(),
              HasSubstr("pose 0 has 2 rotations, expected 1"));
  EXPECT_THAT(SkeletonMotionToBvh(Skeleton(), {}, 30.0).message(), HasSubstr("no joints"));
}

}  // namespace
}  // namespace sfsat
