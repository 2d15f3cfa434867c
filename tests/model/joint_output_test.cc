// The one-joint output directory written by the modeling stage and read back by
// the metrics, and the reader's messages on bad input.
#include "tracker/model/joint_output.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/geometry/rotation.h"
#include "core/io/output_folder.h"
#include "metrics/joint/joint_evaluation.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

OneJointResult SmallResult() {
  OneJointResult r;
  r.joint.kind = JointKind::kHinge;
  r.joint.centre_m = Eigen::Vector3d(0.3, -0.01, 1.1);
  r.joint.axis = Eigen::Vector3d::UnitX();
  r.joint.conditioning.range_deg = 120;
  r.joint.conditioning.dropped = {1};
  for (int i = 0; i < 5; ++i) {
    ColoredSurfacePoint p;
    p.position_in_world = Eigen::Vector3d(0.1 * i, 0.0, 1.0);
    p.color_rgb = Eigen::Vector3f(0.5f, 0.5f, 0.5f);
    r.reference_points.push_back(p);
    r.moving.push_back(i >= 3);
  }
  r.num_moving = 2;
  for (int j = 0; j < 3; ++j) {
    OneJointFrame f;
    f.frame = 2 * j;
    f.base_from_reference = Rigid3d(QuaternionFromAngleAxis(Eigen::Vector3d(0, 0, 0.01 * j)),
                                    Eigen::Vector3d(0.001 * j, 0, 0));
    f.limb_from_reference = Rigid3d(QuaternionFromAngleAxis(Eigen::Vector3d(0.5 * j, 0, 0)),
                                    Eigen::Vector3d(0, 0.002 * j, 0));
    r.frames.push_back(f);
  }
  return r;
}

std::string Dir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/joint_output_" + name;
  fs::remove_all(dir);
  return dir;
}

TEST(WriteOneJoint, RoundTripsThroughTheMetricsReader) {
  const std::string dir = Dir("round_trip");
  const OneJointResult r = SmallResult();
  JointOutputInfo info;
  info.joint = "right_elbow";
  info.sequence = "seq";
  ASSERT_TRUE(WriteOneJoint(dir, r, OneJointOptions(), info).ok());
  auto d = ReadJointDirectory(dir);
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d->joint, "right_elbow");
  EXPECT_EQ(d->kind, "hinge");
  EXPECT_LT((d->centre_m - r.joint.centre_m).norm(), 1e-12);
  // Relative motion i belongs to frames[i + 1]: motion 1 is sequence frame 4.
  EXPECT_EQ(d->dropped_frames, std::vector<int>{4});
  ASSERT_EQ(d->frames.size(), 3u);
  for (size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(d->frames[j].frame, r.frames[j].frame);
    EXPECT_LT(GeodesicAngleRad(d->frames[j].limb_from_reference.rotation,
                               r.frames[j].limb_from_reference.rotation),
              1e-9);
    EXPECT_LT(
        (d->frames[j].base_from_reference.translation - r.frames[j].base_from_reference.translation)
            .norm(),
        1e-12);
  }
  EXPECT_EQ(d->moving, (std::vector<int>{0, 0, 0, 1, 1}));
  EXPECT_TRUE(fs::exists(dir + "/motions.csv"));
  EXPECT_TRUE(fs::exists(dir + "/config.json"));
}

TEST(ReadJointDirectory, NamesTheFileAndTheField) {
  const std::string dir = Dir("hostile");
  JointOutputInfo info;
  info.joint = "left_knee";
  ASSERT_TRUE(WriteOneJoint(dir, SmallResult(), OneJointOptions(), info).ok());
  const auto write = [&](const std::string& text) {
    std::ofstream(dir + "/joint.json") << text;
    return ReadJointDirectory(dir);
  };
  EXPECT_EQ(write("[1, 2]").message(), dir + "/joint.json: not a JSON object");
  EXPECT_EQ(write("{\"joint\": \"a\", \"joint\": \"b\"}").message(),
            dir + "/joint.json: key 'joint' is given twice");
  EXPECT_EQ(write("{\"format\": \"x\"}").message(),
            dir + "/joint.json: format: expected \"sfsat-one-joint\"");
  EXPECT_EQ(
      write("{\"format\": \"sfsat-one-joint\", \"joint\": \"left_knee\", \"kind\": \"hinge\", "
            "\"centre_m\": [1, 2], \"axis\": [1, 0, 0]}")
          .message(),
      dir + "/joint.json: centre_m: expected an array of 3 numbers");
  EXPECT_EQ(
      write("{\"format\": \"sfsat-one-joint\", \"joint\": \"left_knee\", \"kind\": \"slide\"}")
          .message(),
      dir + "/joint.json: kind: expected \"ball\" or \"hinge\"");
  EXPECT_EQ(write("{\"format\": \"sfsat-one-joint\", \"joint\": \"left_knee\", \"kind\": \"ball\", "
                  "\"centre_m\": [1, 2, 3], \"axis\": [1, 0, 0], \"frames\": [{\"frame\": -1}]}")
                .message(),
            dir + "/joint.json: frames[0]: frame: expected an integer >= 0");
  fs::remove(dir + "/joint.json");
  EXPECT_NE(ReadJointDirectory(dir).message().find(dir + "/joint.json"), std::string::npos);
}

// A folder whose writer did not finish (no completion marker) is refused as
// incomplete, even with every file in place.
TEST(ReadJointDirectory, RefusesAFolderWithoutTheMarker) {
  const std::string dir = Dir("unmarked");
  JointOutputInfo info;
  info.joint = "left_knee";
  ASSERT_TRUE(WriteOneJoint(dir, SmallResult(), OneJointOptions(), info).ok());
  ASSERT_TRUE(ReadJointDirectory(dir).ok());
  fs::remove(fs::path(dir) / kOutputMarkerFile);
  EXPECT_EQ(ReadJointDirectory(dir).message(),
            dir +
                ": incomplete joint folder (no valid sfsat_output.json: its writer did not "
                "finish); write it again");
}

}  // namespace
}  // namespace sfsat
