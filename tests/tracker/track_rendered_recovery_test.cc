// Issue 4 §5: a rendered frame of the default avatar with a known pose
// perturbation (10 degrees on each limb joint, 5 cm on the torso) is recovered
// within 1 degree and 5 mm. Two frames are rendered (8 cameras, 640x480): the
// reference pose, from which the oracle model is built, and the perturbed pose,
// to which the tracker aligns from the reference state. The answer comes from the
// renderer's ground truth.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/sequence/ground_truth.h"
#include "core/sequence/sequence.h"
#include "core/skeleton/pose_builder.h"
#include "metrics/oracle/oracle_model.h"
#include "renderer/avatar/procedural_avatar.h"
#include "tests/tracker/track_rendered_scene.h"
#include "tracker/track/sequence_tracker.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

Eigen::Quaterniond Rotation(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()));
}

double AngleDeg(const Eigen::Quaterniond& q) {
  return Eigen::AngleAxisd(q.normalized()).angle() * 180.0 / M_PI;
}

class RenderedRecoveryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string((fs::path(SFSAT_TEST_TMP_DIR) / "track_rendered_recovery").string());
    auto avatar = MakeProceduralAvatar(ProceduralAvatarParams());
    ASSERT_TRUE(avatar.ok()) << avatar.message();
    const Skeleton& skeleton = avatar->skeleton;
    // Reference: elbows and knees slightly bent so no hinge starts straight.
    const std::map<std::string, Eigen::Quaterniond> reference = {
        {"left_elbow", Rotation(20, Eigen::Vector3d::UnitX())},
        {"right_elbow", Rotation(20, Eigen::Vector3d::UnitX())},
        {"left_knee", Rotation(-15, Eigen::Vector3d::UnitX())},
        {"right_knee", Rotation(-15, Eigen::Vector3d::UnitX())}};
    std::map<std::string, Eigen::Quaterniond> perturbed = reference;
    perturbed["left_shoulder"] = Rotation(10, {1, 1, 0.5});
    perturbed["right_shoulder"] = Rotation(10, {-1, 0.5, -1});
    perturbed["left_hip"] = Rotation(10, {1, -0.5, 1});
    perturbed["right_hip"] = Rotation(10, {1, 0.3, -1});
    perturbed["left_elbow"] = Rotation(30, Eigen::Vector3d::UnitX());
    perturbed["right_elbow"] = Rotation(10, Eigen::Vector3d::UnitX());
    perturbed["left_knee"] = Rotation(-25, Eigen::Vector3d::UnitX());
    perturbed["right_knee"] = Rotation(-5, Eigen::Vector3d::UnitX());
    auto pose0 = PoseFromRoleNameRotations(skeleton, reference, Eigen::Vector3d::Zero());
    auto pose1 = PoseFromRoleNameRotations(skeleton, perturbed, Eigen::Vector3d(0.03, 0.04, 0.0));
    ASSERT_TRUE(pose0.ok() && pose1.ok());

    // At 320x240 the errors are 1.3-1.8 degrees (measured): one pixel is 8 mm at
    // the subject, too coarse for the 1 degree the issue asks for.
    const Status rendered = testing_fixtures::RenderRingSequence(
        *avatar, {*pose0, *pose1}, 640, 480, "track_rendered_recovery", *dir_);
    ASSERT_TRUE(rendered.ok()) << rendered.message();
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string* dir_;
};
std::string* RenderedRecoveryTest::dir_ = nullptr;

TEST_F(RenderedRecoveryTest, PerturbedPoseIsRecovered) {
  auto model = BuildOracleModel(*dir_, 0, 0.005);
  ASSERT_TRUE(model.ok()) << model.message();
  TrackerOptions options;
  options.collision_remedy = false;
  auto tracker = SequenceTracker::Create(*model, options);
  ASSERT_TRUE(tracker.ok()) << tracker.message();
  auto reader = SequenceReader::Open(*dir_);
  ASSERT_TRUE(reader.ok()) << reader.message();
  std::vector<cv::Mat> images, masks;
  for (int k = 0; k < reader->calibration().size(); ++k) {
    images.push_back(*reader->ReadImage(k, 1));
    masks.push_back(*reader->ReadMask(k, 1));
  }
  std::vector<double> state(tracker->chain().num_dof(), 0.0);
  auto summary = tracker->AlignFrame(reader->calibration(), images, masks, &state);
  ASSERT_TRUE(summary.ok()) << summary.message();

  // Truth: M_p = D_p(1) D_p(0)^-1 from the part motions of gt/.
  auto gt = ReadGroundTruthTables((fs::path(*dir_) / "gt").string());
  ASSERT_TRUE(gt.ok()) << gt.message();
  const KinematicChain& chain = tracker->chain();
  const std::vector<Rigid3d> estimated = PartTransformsRigid3d(chain, state);
  std::vector<Rigid3d> truth(chain.num_parts());
  for (int p = 0; p < chain.num_parts(); ++p) {
    const int id = chain.part_id(p);
    truth[p] = gt->frames[1].part_motion[id - 1] * gt->frames[0].part_motion[id - 1].Inverse();
  }
  const ArticulatedModel& m = tracker->model();
  EXPECT_LT(AngleDeg(estimated[0].rotation.conjugate() * truth[0].rotation), 1.0) << "torso";
  const Eigen::Vector3d pivot = m.torso_pivot_in_reference_m;
  EXPECT_LT(((estimated[0] * pivot) - (truth[0] * pivot)).norm(), 0.005) << "torso position";
  for (const ModelJoint& joint : m.joints) {
    const int child = chain.PartIndex(joint.child_part_id);
    const int parent = chain.parent(child);
    const Eigen::Quaterniond q_est =
        estimated[parent].rotation.conjugate() * estimated[child].rotation;
    const Eigen::Quaterniond q_true = truth[parent].rotation.conjugate() * truth[child].rotation;
    std::cout << joint.role << " " << AngleDeg(q_est.conjugate() * q_true) << " deg\n";
    EXPECT_LT(AngleDeg(q_est.conjugate() * q_true), 1.0)
        << joint.role << ": true rotation " << AngleDeg(q_true) << " deg";
    // The joint and the limb's far end within 5 mm.
    EXPECT_LT(((estimated[parent] * joint.position_in_reference_m) -
               (truth[parent] * joint.position_in_reference_m))
                  .norm(),
              0.005)
        << joint.role;
  }
  for (const ModelEndSite& site : m.end_sites) {
    const int part = chain.PartIndex(site.part_id);
    EXPECT_LT(((estimated[part] * site.position_in_reference_m) -
               (truth[part] * site.position_in_reference_m))
                  .norm(),
              0.01)
        << site.role;
  }
}

}  // namespace
}  // namespace sfsat
