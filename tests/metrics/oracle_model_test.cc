// The oracle model (metrics/oracle/oracle_model.h) on a tiny synthetic sequence
// written here: a 9-joint skeleton, one square of mesh per part, two cameras.
#include "metrics/oracle/oracle_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "core/camera/rig.h"
#include "core/geometry/rotation.h"
#include "core/ground_truth/ground_truth.h"
#include "core/io/ply.h"
#include "core/model/articulated_model_io.h"
#include "core/sequence/sequence.h"
#include "core/skeleton/body_model.h"
#include "core/skeleton/hinge_axis.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

Skeleton NineJointSkeleton() {
  const auto joint = [](const char* role, int parent, Eigen::Vector3d offset) {
    Joint j;
    j.name = role;
    j.role = role;
    j.parent = parent;
    j.parent_from_joint_rest = Rigid3d::FromTranslation(offset);
    return j;
  };
  return Skeleton(
      {joint("pelvis", -1, {0, 0, 1.0}), joint("left_shoulder", 0, {-0.18, 0, 0.45}),
       joint("left_elbow", 1, {-0.12, 0, -0.25}), joint("right_shoulder", 0, {0.18, 0, 0.45}),
       joint("right_elbow", 3, {0.12, 0, -0.25}), joint("left_hip", 0, {-0.09, 0, -0.05}),
       joint("left_knee", 5, {-0.02, 0, -0.43}), joint("right_hip", 0, {0.09, 0, -0.05}),
       joint("right_knee", 7, {0.02, 0, -0.43})});
}

// One 10 cm square per part, centred 5 cm below the part's root joint at rest.
PlyMesh PartSquares(const Skeleton& skeleton) {
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();
  PlyMesh mesh;
  for (const PartInfo& info : PartTable()) {
    const int root = info.part == BodyPart::kTorso ? 0 : skeleton.FindRole(info.root_role);
    const Eigen::Vector3d c = rest[root].translation - Eigen::Vector3d(0, 0, 0.05);
    const int base = mesh.num_vertices();
    for (const auto& d : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1),
                          Eigen::Vector2d(-1, 1)}) {
      mesh.positions.push_back(
          (c + Eigen::Vector3d(0.05 * d.x(), 0.0, 0.05 * d.y())).cast<float>());
      mesh.colors.push_back({static_cast<uint8_t>(20 * static_cast<int>(info.part)), 100, 200});
      mesh.labels.push_back(static_cast<int>(info.part));
    }
    mesh.triangles.push_back({base, base + 1, base + 2});
    mesh.triangles.push_back({base, base + 2, base + 3});
  }
  return mesh;
}

// The tiny sequence has no gt/depth, so the points keep the mesh's albedo (the
// colors these tests check); image colors are tested on a rendered sequence in
// tests/integration/track_rendered_recovery_test.cc.
OracleModelOptions AlbedoOptions() {
  OracleModelOptions options;
  options.spacing_m = 0.01;
  options.colors_from_images = false;
  return options;
}

// The model round-trips through the format (written to oracle_model/<name>).
void ExpectRoundTrip(const ArticulatedModel& model, const std::string& name, int num_dof) {
  const std::string out = (fs::path(SFSAT_TEST_TMP_DIR) / "oracle_model" / name).string();
  fs::remove_all(out);
  ASSERT_TRUE(WriteArticulatedModel(out, model).ok());
  const auto read = ReadArticulatedModel(out);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(read->points.size(), model.points.size());
  EXPECT_EQ(read->NumDof(), num_dof);
}

class OracleModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    skeleton_ = NineJointSkeleton();
    // Frame 0 at rest; frame 1: body shifted and turned, left shoulder swung 40 deg about Z.
    SkeletonPose pose = SkeletonPose::Rest(skeleton_.num_joints());
    pose.root_translation = Eigen::Vector3d(0.1, -0.05, 0.02);
    pose.local_rotations[0] = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    shoulder_swing_ = Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(40), Eigen::Vector3d::UnitZ()));
    pose.local_rotations[1] = shoulder_swing_;
    pose.local_rotations[2] = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
    WriteSequence(pose, PartSquares(skeleton_));
  }

  // Writes the two-frame sequence of skeleton_ into dir_: frame 0 at rest, frame 1
  // at `moved`, two 32x24 cameras, gt/ tables and the mesh.
  void WriteSequence(const SkeletonPose& moved, const PlyMesh& mesh) {
    // One directory per test: ctest -j runs the cases of this suite in parallel.
    dir_ = (fs::path(SFSAT_TEST_TMP_DIR) / "oracle_model" /
            ::testing::UnitTest::GetInstance()->current_test_info()->name() / "seq")
               .string();
    std::error_code ec;
    fs::remove_all(dir_, ec);
    ASSERT_TRUE(skeleton_.Validate().ok()) << skeleton_.Validate().message();
    RingRigOptions rig_options;
    rig_options.num_cameras = 2;
    rig_options.width = 32;
    rig_options.height = 24;
    const CameraRig rig = MakeRingRig(rig_options);
    SequenceInfo info;
    info.num_frames = 2;
    info.width = 32;
    info.height = 24;
    info.camera_names = {rig.cameras[0].name, rig.cameras[1].name};
    info.scenario = "oracle_test";
    auto writer = SequenceWriter::Create(dir_, info, rig);
    ASSERT_TRUE(writer.ok()) << writer.message();
    for (int f = 0; f < 2; ++f) {
      for (int k = 0; k < 2; ++k) {
        cv::Mat image(24, 32, CV_8UC3, cv::Scalar(10 * f, 20 * k, 30));
        cv::Mat mask = cv::Mat::zeros(24, 32, CV_8UC1);
        mask(cv::Rect(10, 5, 8 + f, 10)).setTo(255);
        ASSERT_TRUE(writer->WriteImage(k, f, image).ok());
        ASSERT_TRUE(writer->WriteMask(k, f, mask).ok());
      }
    }
    ASSERT_TRUE(writer->Finalize().ok());
    const std::vector<Rigid3d> rest = skeleton_.WorldFromJointRest();
    GroundTruth gt;
    gt.skeleton = skeleton_;
    gt.reference_pose = SkeletonPose::Rest(skeleton_.num_joints());
    gt.frames.push_back(ComputeGroundTruthFrame(skeleton_, rest, rest));
    gt.frames.push_back(ComputeGroundTruthFrame(skeleton_, skeleton_.WorldFromJoint(moved), rest));
    moved_ = gt.frames[1];
    const std::string gt_dir = dir_ + "/gt";
    ASSERT_TRUE(WriteGroundTruthTables(gt_dir, gt).ok());
    mesh_ = mesh;
    ASSERT_TRUE(WritePly(gt_dir + "/mesh_reference.ply", mesh_).ok());
  }

  std::string dir_;
  Skeleton skeleton_;
  PlyMesh mesh_;
  GroundTruthFrame moved_;
  Eigen::Quaterniond shoulder_swing_;
};

TEST_F(OracleModelTest, RestFrameSamplesTheMeshWithPartsAndColors) {
  const auto model = BuildOracleModel(dir_, 0, AlbedoOptions());
  ASSERT_TRUE(model.ok()) << model.message();
  // 9 squares of 0.01 m^2 at one point per 1e-4 m^2: about 900 points.
  EXPECT_NEAR(static_cast<double>(model->points.size()), 900.0, 90.0);
  std::vector<int> per_part(10, 0);
  for (const ModelPoint& p : model->points) {
    ++per_part[p.part_id];
    EXPECT_NEAR(p.color_rgb.x(), 20.0 * p.part_id / 255.0, 1e-6);
    // On its part's square: y = 0, within 5 cm of the square's centre in x and z.
    const PartInfo& info = PartTable()[p.part_id - 1];
    const int root = info.part == BodyPart::kTorso ? 0 : skeleton_.FindRole(info.root_role);
    const Eigen::Vector3d c =
        skeleton_.WorldFromJointRest()[root].translation - Eigen::Vector3d(0, 0, 0.05);
    EXPECT_NEAR(p.position_in_reference_m.y(), 0.0, 1e-6);
    EXPECT_LE(std::abs(p.position_in_reference_m.x() - c.x()), 0.05 + 1e-6);
    EXPECT_LE(std::abs(p.position_in_reference_m.z() - c.z()), 0.05 + 1e-6);
  }
  for (int part = 1; part <= 9; ++part) EXPECT_GT(per_part[part], 70) << part;
  // Rest pose: hinge axes are the avatar's (world x for limbs hanging down, as
  // here), joints at their rest positions.
  const int elbow = model->FindJoint("left_elbow");
  const Eigen::Vector3d rest_axis = RestHingeAxis(skeleton_, skeleton_.FindRole("left_elbow"));
  EXPECT_NEAR((rest_axis - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR((model->joints[elbow].hinge_axis_in_reference - rest_axis).norm(), 0, 1e-12);
  EXPECT_NEAR(
      (model->joints[elbow].position_in_reference_m - skeleton_.WorldFromJointRest()[2].translation)
          .norm(),
      0, 1e-9);
  EXPECT_NEAR((model->torso_pivot_in_reference_m - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-9);
  EXPECT_EQ(model->reference_images.size(), 2u);
  EXPECT_EQ(model->provenance.at("builder"), "oracle");
}

TEST_F(OracleModelTest, MovedFrameCarriesPointsJointsAndAxes) {
  const auto rest_model = BuildOracleModel(dir_, 0, AlbedoOptions());
  const auto model = BuildOracleModel(dir_, 1, AlbedoOptions());
  ASSERT_TRUE(model.ok()) << model.message();
  ASSERT_TRUE(rest_model.ok());
  // Same seed, same samples: frame 1's points are frame 0's moved by the part motions.
  ASSERT_EQ(model->points.size(), rest_model->points.size());
  for (size_t i = 0; i < model->points.size(); ++i) {
    const int part = model->points[i].part_id;
    EXPECT_NEAR((model->points[i].position_in_reference_m -
                 moved_.part_motion[part - 1] * rest_model->points[i].position_in_reference_m)
                    .norm(),
                0.0, 1e-6);
  }
  // The elbow's hinge axis turns with the shoulder: torso yaw, then the 40 deg swing.
  const int elbow = model->FindJoint("left_elbow");
  const Eigen::Vector3d expected = moved_.world_from_joint[1].rotation *
                                   RestHingeAxis(skeleton_, skeleton_.FindRole("left_elbow"));
  EXPECT_NEAR((model->joints[elbow].hinge_axis_in_reference - expected).norm(), 0, 1e-9);
  EXPECT_NEAR(
      (model->joints[elbow].position_in_reference_m - moved_.world_from_joint[2].translation)
          .norm(),
      0, 1e-9);
  ExpectRoundTrip(*model, "model", 22);
}

TEST_F(OracleModelTest, HostileInputs) {
  EXPECT_THAT(BuildOracleModel(dir_, 0, 0.01).message(),
              ::testing::HasSubstr("gt/depth"));  // image colors need the depth maps
  EXPECT_THAT(BuildOracleModel(dir_, 5, 0.01).message(),
              ::testing::HasSubstr("frame 5 out of range"));
  EXPECT_THAT(BuildOracleModel(dir_, 0, 0.0).message(), ::testing::HasSubstr("spacing_m"));
  PlyMesh unlabeled = mesh_;
  unlabeled.labels.clear();
  ASSERT_TRUE(WritePly(dir_ + "/gt/mesh_reference.ply", unlabeled).ok());
  EXPECT_THAT(BuildOracleModel(dir_, 0, AlbedoOptions()).message(),
              ::testing::HasSubstr("mesh_reference.ply: expected a vertex property 'part'"));
  PlyMesh bad = mesh_;
  bad.labels[3] = 12;
  ASSERT_TRUE(WritePly(dir_ + "/gt/mesh_reference.ply", bad).ok());
  EXPECT_THAT(BuildOracleModel(dir_, 0, AlbedoOptions()).message(),
              ::testing::HasSubstr("vertex 3: property 'part': 12 is not a body part id"));
  fs::remove(dir_ + "/gt/mesh_reference.ply");
  EXPECT_THAT(BuildOracleModel(dir_, 0, AlbedoOptions()).message(),
              ::testing::HasSubstr("mesh_reference.ply"));
}

// The spine model: the skeleton gains a spine joint 10 cm above the pelvis that
// carries the shoulders, and the torso a second square above it.
class OracleSpineModelTest : public OracleModelTest {
 protected:
  void SetUp() override {
    Skeleton plain = NineJointSkeleton();
    std::vector<Joint> joints = plain.joints();
    Joint spine;
    spine.name = "spine";
    spine.role = "spine";
    spine.parent = 0;
    spine.parent_from_joint_rest = Rigid3d::FromTranslation({0, 0, 0.1});
    // Insert after the pelvis; the shoulders hang off the spine 0.35 m above it.
    joints.insert(joints.begin() + 1, spine);
    for (size_t j = 2; j < joints.size(); ++j) {
      joints[j].parent = joints[j].parent >= 1 ? joints[j].parent + 1 : 0;
      if (joints[j].role == "left_shoulder" || joints[j].role == "right_shoulder") {
        joints[j].parent = 1;
        joints[j].parent_from_joint_rest.translation.z() -= 0.1;
      }
    }
    skeleton_ = Skeleton(joints);
    PlyMesh mesh = PartSquares(skeleton_);
    // The second torso square: 10 cm wide, from 2 cm to 12 cm above the spine joint.
    const Eigen::Vector3d c = skeleton_.WorldFromJointRest()[1].translation;
    const int base = mesh.num_vertices();
    for (const auto& d : {Eigen::Vector2d(-1, 0.02), Eigen::Vector2d(1, 0.02),
                          Eigen::Vector2d(1, 0.12), Eigen::Vector2d(-1, 0.12)}) {
      mesh.positions.push_back((c + Eigen::Vector3d(0.05 * d.x(), 0.0, d.y())).cast<float>());
      mesh.colors.push_back({20, 100, 200});
      mesh.labels.push_back(static_cast<int>(BodyPart::kTorso));
    }
    mesh.triangles.push_back({base, base + 1, base + 2});
    mesh.triangles.push_back({base, base + 2, base + 3});
    // Frame 1: the body turned and shifted, the spine bent 30 deg forward about X.
    SkeletonPose pose = SkeletonPose::Rest(skeleton_.num_joints());
    pose.root_translation = Eigen::Vector3d(0.1, -0.05, 0.02);
    pose.local_rotations[0] = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    spine_bend_ = Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(30), Eigen::Vector3d::UnitX()));
    pose.local_rotations[1] = spine_bend_;
    WriteSequence(pose, mesh);
    spine_rest_ = skeleton_.WorldFromJointRest()[1].translation;
  }
  OracleModelOptions SpineOptions() const {
    OracleModelOptions options = AlbedoOptions();
    options.trunk_joints = {"spine"};
    return options;
  }
  Eigen::Quaterniond spine_bend_;
  Eigen::Vector3d spine_rest_;
};

TEST_F(OracleSpineModelTest, TorsoSplitsAtTheSpineJoint) {
  const auto model = BuildOracleModel(dir_, 0, SpineOptions());
  ASSERT_TRUE(model.ok()) << model.message();
  EXPECT_EQ(model->NumDof(), 25);
  ASSERT_EQ(model->parts.size(), 10u);
  EXPECT_EQ(model->parts[1].id, kFirstTrunkSegmentPartId);
  EXPECT_EQ(model->parts[1].name, "torso_spine");
  EXPECT_EQ(model->parts[model->FindPart(static_cast<int>(BodyPart::kLeftUpperArm))].parent_id,
            kFirstTrunkSegmentPartId);
  const int spine = model->FindJoint("spine");
  ASSERT_EQ(spine, 0);
  EXPECT_NEAR((model->joints[spine].position_in_reference_m - spine_rest_).norm(), 0, 1e-9);
  // The upper square is the upper torso, the pelvis square stays the torso.
  int upper = 0, lower = 0;
  for (const ModelPoint& p : model->points) {
    if (p.part_id == kFirstTrunkSegmentPartId) {
      ++upper;
      EXPECT_GE(p.position_in_reference_m.z(), spine_rest_.z());
    } else if (p.part_id == static_cast<int>(BodyPart::kTorso)) {
      ++lower;
      EXPECT_LT(p.position_in_reference_m.z(), spine_rest_.z());
    }
  }
  EXPECT_GT(upper, 70);
  EXPECT_GT(lower, 70);
  const nlohmann::json& motions = model->provenance.at("reference_part_motions");
  EXPECT_EQ(motions.size(), 10u);
  EXPECT_EQ(motions.back().at("part"), kFirstTrunkSegmentPartId);
  EXPECT_EQ(model->provenance.at("trunk_joints"), nlohmann::json::array({"spine"}));
  // The paper's model from the same data has one torso of both squares.
  const auto paper = BuildOracleModel(dir_, 0, AlbedoOptions());
  ASSERT_TRUE(paper.ok()) << paper.message();
  EXPECT_EQ(paper->NumDof(), 22);
  EXPECT_EQ(paper->points.size(), model->points.size());
}

TEST_F(OracleSpineModelTest, BentFrameMovesTheUpperTorsoWithTheSpine) {
  const auto rest_model = BuildOracleModel(dir_, 0, SpineOptions());
  const auto model = BuildOracleModel(dir_, 1, SpineOptions());
  ASSERT_TRUE(model.ok()) << model.message();
  ASSERT_TRUE(rest_model.ok());
  ASSERT_EQ(model->points.size(), rest_model->points.size());
  // The upper torso moves by the spine joint's motion: the torso's yaw, then the bend
  // about the spine joint.
  const Rigid3d& pelvis_motion = moved_.part_motion[0];
  const Rigid3d upper_motion =
      moved_.world_from_joint[1] * skeleton_.WorldFromJointRest()[1].Inverse();
  EXPECT_NEAR(Eigen::AngleAxisd(pelvis_motion.rotation.conjugate() * upper_motion.rotation).angle(),
              DegToRad(30), 1e-9);
  for (size_t i = 0; i < model->points.size(); ++i) {
    const int part = model->points[i].part_id;
    ASSERT_EQ(part, rest_model->points[i].part_id);
    const Rigid3d& motion =
        part == kFirstTrunkSegmentPartId ? upper_motion : moved_.part_motion[part - 1];
    EXPECT_NEAR((model->points[i].position_in_reference_m -
                 motion * rest_model->points[i].position_in_reference_m)
                    .norm(),
                0.0, 1e-6);
  }
  // The shoulders ride on the upper torso.
  const int shoulder = model->FindJoint("left_shoulder");
  const int shoulder_joint = skeleton_.FindRole("left_shoulder");
  EXPECT_NEAR((model->joints[shoulder].position_in_reference_m -
               upper_motion * skeleton_.WorldFromJointRest()[shoulder_joint].translation)
                  .norm(),
              0, 1e-9);
  ExpectRoundTrip(*model, "spine_model", 25);
}

TEST_F(OracleModelTest, TrunkJointsMustBeTorsoJointsOfTheSkeleton) {
  OracleModelOptions options = AlbedoOptions();
  options.trunk_joints = {"spine"};
  EXPECT_THAT(BuildOracleModel(dir_, 0, options).message(),
              ::testing::HasSubstr("skeleton.json: trunk_joints: 'spine': no joint of the "
                                   "skeleton has this role"));
  options.trunk_joints = {"left_elbow"};
  EXPECT_THAT(BuildOracleModel(dir_, 0, options).message(),
              ::testing::HasSubstr("trunk_joints: 'left_elbow' is not a torso joint"));
}

TEST_F(OracleSpineModelTest, TrunkJointsMustGoUp) {
  OracleModelOptions options = SpineOptions();
  options.trunk_joints = {"spine", "pelvis"};
  EXPECT_THAT(BuildOracleModel(dir_, 0, options).message(),
              ::testing::HasSubstr("'pelvis' is not a torso joint above the pelvis"));
  options.trunk_joints = {"spine", "spine"};
  EXPECT_THAT(BuildOracleModel(dir_, 0, options).message(),
              ::testing::HasSubstr("'spine' is not above the joint before it"));
}

}  // namespace
}  // namespace sfsat
