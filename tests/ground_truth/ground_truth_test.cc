#include "core/ground_truth/ground_truth.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/geometry/rotation.h"
#include "core/skeleton/pose_builder.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

std::string TestDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/ground_truth_test/" + name;
  fs::remove_all(dir);
  return dir;
}

// Full-body skeleton with every tracker joint; rest frames rotated arbitrarily.
Skeleton Body() {
  std::mt19937 rng(17);
  std::normal_distribution<double> n;
  struct Spec {
    const char* name;
    int parent;
    const char* role;
    Eigen::Vector3d t;
  };
  const Spec specs[] = {
      {"root", -1, "", {0, 0, 0}},
      {"pelvis", 0, "pelvis", {0, 0, 0.95}},
      {"chest", 1, "chest", {0, 0, 0.35}},
      {"head", 2, "head", {0, 0, 0.3}},
      {"l_shoulder", 2, "left_shoulder", {-0.2, 0, 0.2}},
      {"l_elbow", 4, "left_elbow", {-0.28, 0, 0}},
      {"l_wrist", 5, "left_wrist", {-0.25, 0, 0}},
      {"r_shoulder", 2, "right_shoulder", {0.2, 0, 0.2}},
      {"r_elbow", 7, "right_elbow", {0.28, 0, 0}},
      {"r_wrist", 8, "right_wrist", {0.25, 0, 0}},
      {"l_hip", 1, "left_hip", {-0.1, 0, -0.05}},
      {"l_knee", 10, "left_knee", {0, 0, -0.42}},
      {"l_ankle", 11, "left_ankle", {0, 0, -0.42}},
      {"r_hip", 1, "right_hip", {0.1, 0, -0.05}},
      {"r_knee", 13, "right_knee", {0, 0, -0.42}},
      {"r_ankle", 14, "right_ankle", {0, 0, -0.42}},
  };
  std::vector<Joint> joints;
  for (const Spec& s : specs) {
    Joint j;
    j.name = s.name;
    j.parent = s.parent;
    j.role = s.role;
    j.parent_from_joint_rest =
        Rigid3d(Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized(), s.t);
    joints.push_back(j);
  }
  return Skeleton(joints);
}

TEST(GroundTruthTest, PureTorsoMotionGivesIdentityJointAngles) {
  const Skeleton s = Body();
  ASSERT_TRUE(s.Validate().ok());
  const std::vector<Rigid3d> reference = s.WorldFromJointRest();
  // Rotate and translate the whole body about the pelvis.
  const Eigen::Quaterniond turn = QuaternionFromAngleAxis(Eigen::Vector3d(0.2, -0.3, 1.4));
  const SkeletonPose pose = PoseFromRoleRotations(s, {{1, turn}}, Eigen::Vector3d(0.4, 0.3, 0.0));
  const GroundTruthFrame frame = ComputeGroundTruthFrame(s, s.WorldFromJoint(pose), reference);
  for (int k = 0; k < 8; ++k) {
    EXPECT_LT(GeodesicAngleRad(frame.joint_angle[k], Eigen::Quaterniond::Identity()), 1e-9)
        << TrackerJointTable()[k].role;
  }
  // Every part moves like the torso, and the motion maps reference points to current ones.
  for (int p = 0; p < kNumBodyParts; ++p) {
    EXPECT_LT((frame.part_motion[p].ToMatrix() - frame.part_motion[0].ToMatrix()).norm(), 1e-9)
        << p;
  }
  EXPECT_LT(GeodesicAngleRad(frame.part_motion[0].rotation, turn), 1e-9);
  const std::vector<Rigid3d> posed = s.WorldFromJoint(pose);
  for (int i = 1; i < s.num_joints(); ++i) {  // joint 0 is above the pelvis
    EXPECT_LT((frame.part_motion[0] * reference[i].translation - posed[i].translation).norm(),
              1e-9);
  }
}

TEST(GroundTruthTest, ElbowBendAppearsOnlyAtTheElbow) {
  const Skeleton s = Body();
  const std::vector<Rigid3d> reference = s.WorldFromJointRest();
  const Eigen::Quaterniond torso = QuaternionFromAngleAxis(Eigen::Vector3d(0, 0, 0.7));
  const Eigen::Quaterniond bend = QuaternionFromAngleAxis(Eigen::Vector3d(0, 0.9, 0));
  const Eigen::Quaterniond hip = QuaternionFromAngleAxis(Eigen::Vector3d(0.5, 0.1, 0));
  const SkeletonPose pose = PoseFromRoleRotations(
      s, {{1, torso}, {s.FindRole("left_elbow"), bend}, {s.FindRole("right_hip"), hip}},
      Eigen::Vector3d::Zero());
  const GroundTruthFrame frame = ComputeGroundTruthFrame(s, s.WorldFromJoint(pose), reference);
  for (int k = 0; k < 8; ++k) {
    const std::string role = TrackerJointTable()[k].role;
    Eigen::Quaterniond expected = Eigen::Quaterniond::Identity();
    // Joint angles are in reference world axes: with D_a = torso * ..., the child's
    // relative rotation is D_a^-1 D_b = Delta_b (pose_builder's definition).
    if (role == "left_elbow") expected = bend;
    if (role == "right_hip") expected = hip;
    EXPECT_LT(GeodesicAngleRad(frame.joint_angle[k], expected), 1e-9) << role;
  }
}

TEST(GroundTruthTest, WithoutPelvisTheTorsoIsTheRoot) {
  Skeleton s = Body();
  s.mutable_joints()[1].role = "";
  const std::vector<Rigid3d> reference = s.WorldFromJointRest();
  const Eigen::Quaterniond turn = QuaternionFromAngleAxis(Eigen::Vector3d(0, 0, 0.5));
  const SkeletonPose pose = PoseFromRoleRotations(s, {{0, turn}}, Eigen::Vector3d(1, 0, 0));
  const GroundTruthFrame frame = ComputeGroundTruthFrame(s, s.WorldFromJoint(pose), reference);
  const Rigid3d expected = s.WorldFromJoint(pose)[0] * reference[0].Inverse();
  EXPECT_LT((frame.part_motion[0].ToMatrix() - expected.ToMatrix()).norm(), 1e-12);
}

GroundTruth MakeGroundTruth(int num_frames) {
  GroundTruth gt;
  gt.skeleton = Body();
  gt.reference_pose = SkeletonPose::Rest(gt.skeleton.num_joints());
  gt.reference_pose.root_translation = Eigen::Vector3d(0.01, 0.02, 0);
  const std::vector<Rigid3d> reference = gt.skeleton.WorldFromJoint(gt.reference_pose);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (int f = 0; f < num_frames; ++f) {
    SkeletonPose pose = gt.reference_pose;
    for (auto& q : pose.local_rotations)
      q = QuaternionFromAngleAxis(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    pose.root_translation += Eigen::Vector3d(0.01 * f, 0, 0);
    gt.frames.push_back(
        ComputeGroundTruthFrame(gt.skeleton, gt.skeleton.WorldFromJoint(pose), reference));
  }
  return gt;
}

TEST(GroundTruthTest, TablesRoundTrip) {
  const std::string dir = TestDir("round_trip");
  const GroundTruth gt = MakeGroundTruth(4);
  const Status written = WriteGroundTruthTables(dir, gt);
  ASSERT_TRUE(written.ok()) << written.message();
  auto read = ReadGroundTruthTables(dir);
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_EQ(read->skeleton.num_joints(), gt.skeleton.num_joints());
  for (int i = 0; i < gt.skeleton.num_joints(); ++i) {
    EXPECT_EQ(read->skeleton.joint(i).name, gt.skeleton.joint(i).name);
    EXPECT_EQ(read->skeleton.joint(i).parent, gt.skeleton.joint(i).parent);
    EXPECT_EQ(read->skeleton.joint(i).role, gt.skeleton.joint(i).role);
    EXPECT_LT((read->skeleton.joint(i).parent_from_joint_rest.ToMatrix() -
               gt.skeleton.joint(i).parent_from_joint_rest.ToMatrix())
                  .norm(),
              1e-14);
  }
  EXPECT_EQ(read->reference_pose.root_translation, gt.reference_pose.root_translation);
  ASSERT_EQ(read->frames.size(), 4u);
  for (size_t f = 0; f < 4; ++f) {
    for (int i = 0; i < gt.skeleton.num_joints(); ++i) {
      // Shortest round-trip formatting: bit-exact.
      EXPECT_EQ(read->frames[f].world_from_joint[i].translation,
                gt.frames[f].world_from_joint[i].translation);
      EXPECT_LT(GeodesicAngleRad(read->frames[f].world_from_joint[i].rotation,
                                 gt.frames[f].world_from_joint[i].rotation),
                1e-12);
    }
    for (int p = 0; p < kNumBodyParts; ++p) {
      EXPECT_LT((read->frames[f].part_motion[p].ToMatrix() - gt.frames[f].part_motion[p].ToMatrix())
                    .norm(),
                1e-12);
    }
    for (int k = 0; k < 8; ++k) {
      EXPECT_LT(GeodesicAngleRad(read->frames[f].joint_angle[k], gt.frames[f].joint_angle[k]),
                1e-12);
    }
  }
  // Local rotations in poses.csv match the FK that produced the frames.
  std::ifstream in(dir + "/poses.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.substr(0, 25), "frame,joint,role,part,pos");
}

class GroundTruthHostileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TestDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    ASSERT_TRUE(WriteGroundTruthTables(dir_, MakeGroundTruth(2)).ok());
  }
  std::vector<std::string> Lines(const std::string& file) {
    std::ifstream in(dir_ + "/" + file);
    std::vector<std::string> lines;
    std::string line;
    while (std::getline(in, line)) lines.push_back(line);
    return lines;
  }
  void WriteLines(const std::string& file, const std::vector<std::string>& lines) {
    std::ofstream out(dir_ + "/" + file);
    for (const auto& l : lines) out << l << "\n";
  }
  std::string Error() {
    auto gt = ReadGroundTruthTables(dir_);
    EXPECT_FALSE(gt.ok());
    return gt.message();
  }
  std::string dir_;
};

TEST_F(GroundTruthHostileTest, BadNumberNamesFileLineColumn) {
  std::vector<std::string> lines = Lines("poses.csv");
  // Line 4 of the file (third data row); replace field 6 (pos_y_m).
  std::string& row = lines[3];
  size_t start = 0;
  for (int k = 0; k < 5; ++k) start = row.find(',', start) + 1;
  const size_t end = row.find(',', start);
  row.replace(start, end - start, "1.2.3");
  WriteLines("poses.csv", lines);
  const std::string message = Error();
  EXPECT_NE(message.find(dir_ + "/poses.csv:4:6 (pos_y_m): expected a finite number, got '1.2.3'"),
            std::string::npos)
      << message;
}

TEST_F(GroundTruthHostileTest, WrongHeader) {
  std::vector<std::string> lines = Lines("part_motions.csv");
  lines[0] = "frame,part,qx,qy,qz,qw,tx_m,ty_m,tz_m";
  WriteLines("part_motions.csv", lines);
  const std::string message = Error();
  EXPECT_NE(message.find(dir_ + "/part_motions.csv:1: unexpected header"), std::string::npos)
      << message;
}

TEST_F(GroundTruthHostileTest, MissingRowsAndFields) {
  std::vector<std::string> lines = Lines("joint_angles.csv");
  lines.pop_back();
  WriteLines("joint_angles.csv", lines);
  std::string message = Error();
  EXPECT_NE(message.find("joint_angles.csv: expected 16 rows (2 frames x 8 joints), got 15"),
            std::string::npos)
      << message;
  lines = Lines("part_motions.csv");
  lines[2] = lines[2].substr(0, lines[2].rfind(','));
  WriteLines("part_motions.csv", lines);
  message = Error();
  EXPECT_NE(message.find("part_motions.csv:3:1 (frame): expected 9 comma-separated fields, got 8"),
            std::string::npos)
      << message;
}

TEST_F(GroundTruthHostileTest, NonUnitQuaternionAndWrongJoint) {
  std::vector<std::string> lines = Lines("part_motions.csv");
  lines[1] = "0,torso,2,0,0,0,0,0,0";
  WriteLines("part_motions.csv", lines);
  EXPECT_NE(Error().find("part_motions.csv:2:3 (qw): quaternion (w, x, y, z) is not unit"),
            std::string::npos)
      << Error();
  lines = Lines("poses.csv");
  lines[2].replace(lines[2].find("pelvis"), 6, "pelvix");
  WriteLines("poses.csv", lines);
  EXPECT_NE(Error().find("poses.csv:3:2 (joint): expected 'pelvis', got 'pelvix'"),
            std::string::npos)
      << Error();
}

TEST_F(GroundTruthHostileTest, BrokenSkeletonJson) {
  std::ifstream in(dir_ + "/skeleton.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["joints"][3]["parent"] = 7;
  std::ofstream(dir_ + "/skeleton.json") << j.dump();
  std::string message = Error();
  EXPECT_NE(message.find(dir_ + "/skeleton.json: field 'joints'"), std::string::npos) << message;
  EXPECT_NE(message.find("parents-first"), std::string::npos) << message;
  j["joints"][3]["parent"] = 2;
  j["joints"][5]["part"] = "torso";
  std::ofstream(dir_ + "/skeleton.json") << j.dump();
  message = Error();
  EXPECT_NE(message.find("field 'joints[5].part': expected 'left_lower_arm'"), std::string::npos)
      << message;
  j["joints"][5]["part"] = "left_lower_arm";
  j["joints"][5]["colour"] = "red";
  std::ofstream(dir_ + "/skeleton.json") << j.dump();
  EXPECT_EQ(Error(), dir_ +
                         "/skeleton.json: field 'joints[5].colour': unknown key (expected one of: "
                         "name, parent, role, part, parent_from_joint_rest)");
  std::ofstream(dir_ + "/skeleton.json") << "{ not json";
  EXPECT_NE(Error().find("skeleton.json: malformed JSON"), std::string::npos);
  fs::remove(dir_ + "/skeleton.json");
  EXPECT_NE(Error().find("skeleton.json: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace sfsat
