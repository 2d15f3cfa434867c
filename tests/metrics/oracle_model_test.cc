// The oracle model (metrics/oracle/oracle_model.h) on a tiny synthetic sequence
// written here: a 9-joint skeleton, one square of mesh per part, two cameras.
#include "metrics/oracle/oracle_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "core/camera/rig.h"
#include "core/geometry/rotation.h"
#include "core/io/ply.h"
#include "core/model/articulated_model_io.h"
#include "core/sequence/ground_truth.h"
#include "core/sequence/sequence.h"
#include "core/skeleton/body_model.h"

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
// tests/tracker/track_rendered_recovery_test.cc.
OracleModelOptions AlbedoOptions() {
  OracleModelOptions options;
  options.spacing_m = 0.01;
  options.colors_from_images = false;
  return options;
}

class OracleModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test: ctest -j runs the cases of this suite in parallel.
    dir_ = (fs::path(SFSAT_TEST_TMP_DIR) / "oracle_model" /
            ::testing::UnitTest::GetInstance()->current_test_info()->name() / "seq")
               .string();
    std::error_code ec;
    fs::remove_all(dir_, ec);
    skeleton_ = NineJointSkeleton();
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

    // Frame 0 at rest; frame 1: body shifted and turned, left shoulder swung 40 deg about Z.
    const std::vector<Rigid3d> rest = skeleton_.WorldFromJointRest();
    SkeletonPose pose = SkeletonPose::Rest(skeleton_.num_joints());
    pose.root_translation = Eigen::Vector3d(0.1, -0.05, 0.02);
    pose.local_rotations[0] = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    shoulder_swing_ = Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(40), Eigen::Vector3d::UnitZ()));
    pose.local_rotations[1] = shoulder_swing_;
    pose.local_rotations[2] = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
    GroundTruth gt;
    gt.skeleton = skeleton_;
    gt.reference_pose = SkeletonPose::Rest(skeleton_.num_joints());
    gt.frames.push_back(ComputeGroundTruthFrame(skeleton_, rest, rest));
    gt.frames.push_back(ComputeGroundTruthFrame(skeleton_, skeleton_.WorldFromJoint(pose), rest));
    moved_ = gt.frames[1];
    const std::string gt_dir = dir_ + "/gt";
    ASSERT_TRUE(WriteGroundTruthTables(gt_dir, gt).ok());
    mesh_ = PartSquares(skeleton_);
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
  // Rest pose: hinge axes are world X, joints at their rest positions.
  const int elbow = model->FindJoint("left_elbow");
  EXPECT_NEAR((model->joints[elbow].hinge_axis_in_reference - Eigen::Vector3d::UnitX()).norm(), 0,
              1e-12);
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
  const Eigen::Vector3d expected = moved_.world_from_joint[1].rotation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR((model->joints[elbow].hinge_axis_in_reference - expected).norm(), 0, 1e-9);
  EXPECT_NEAR(std::acos(expected.x()), 0.3 + DegToRad(40), 1e-9);
  EXPECT_NEAR(
      (model->joints[elbow].position_in_reference_m - moved_.world_from_joint[2].translation)
          .norm(),
      0, 1e-9);
  // The model round-trips through the format.
  const std::string out = (fs::path(SFSAT_TEST_TMP_DIR) / "oracle_model" / "model").string();
  fs::remove_all(out);
  ASSERT_TRUE(WriteArticulatedModel(out, *model).ok());
  const auto read = ReadArticulatedModel(out);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(read->points.size(), model->points.size());
  EXPECT_EQ(read->NumDof(), 22);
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

}  // namespace
}  // namespace sfsat
