// The first frame's torso hypotheses (tracker/track/initial_pose.h,
// TorsoPoseHypotheses; TrackerOptions::initialisation.torso_hypotheses) on the
// default avatar rendered in its reference pose: the hypotheses are yaws at
// least 90 degrees apart, the best first, and tracking the frame from them
// finds the reference pose.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/testing/track_first_frame.h"
#include "tracker/track/initial_pose.h"
#include "tracker/track/tracking_frame.h"
#include "tracker/track/tracking_model.h"

namespace sfsat {
namespace {

double YawDeg(const std::vector<double>& state) {
  return Eigen::Vector3d(state[0], state[1], state[2]).norm() * 180.0 / M_PI *
         (state[2] < 0 ? -1.0 : 1.0);
}

class TorsoHypothesesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_fixtures::PerTestDirectory("track_torso_hypotheses");
    const Status rendered =
        testing_fixtures::RenderReferencePoseFrame("track_torso_hypotheses", dir_);
    ASSERT_TRUE(rendered.ok()) << rendered.message();
  }
  std::string dir_;
};

TEST_F(TorsoHypothesesTest, YawsAreApartAndTheBestComesFirst) {
  const auto loaded = testing_fixtures::LoadOracleModelAndChain(dir_);
  ASSERT_TRUE(loaded);
  TrackerOptions options;
  options.remedy.enabled = false;
  auto model = PrepareTrackingModel(loaded->model, options);
  ASSERT_TRUE(model.ok()) << model.message();
  auto reader = SequenceReader::Open(dir_);
  ASSERT_TRUE(reader.ok()) << reader.message();
  std::vector<cv::Mat> images, masks;
  for (int k = 0; k < reader->calibration().size(); ++k) {
    images.push_back(*reader->ReadImage(k, 0));
    masks.push_back(*reader->ReadMask(k, 0));
  }
  auto frame = PrepareTrackingFrame(reader->calibration(), images, masks, options);
  ASSERT_TRUE(frame.ok()) << frame.message();
  const auto hypotheses = TorsoPoseHypotheses(*model, options, *frame, 3);
  ASSERT_EQ(hypotheses.size(), 3u);
  EXPECT_EQ(hypotheses[0], SearchTorsoPose(*model, options, *frame));
  EXPECT_NEAR(YawDeg(hypotheses[0]), 0.0, 1e-9);  // the frame is the reference pose
  for (size_t a = 0; a < hypotheses.size(); ++a) {
    for (size_t b = a + 1; b < hypotheses.size(); ++b) {
      double d = std::fmod(std::abs(YawDeg(hypotheses[a]) - YawDeg(hypotheses[b])), 360.0);
      d = std::min(d, 360.0 - d);
      EXPECT_GE(d, 90.0 - 1e-9) << a << " " << b;
    }
  }
}

TEST_F(TorsoHypothesesTest, TrackingFromTwoHypothesesFindsTheReferencePose) {
  const auto loaded = testing_fixtures::LoadOracleModelAndChain(dir_);
  ASSERT_TRUE(loaded);
  TrackerOptions options;
  options.remedy.enabled = false;
  options.initialisation.torso_hypotheses = 2;
  double max_error_deg = 1e9;
  testing_fixtures::TrackFirstFrame(loaded->model, options, dir_, &max_error_deg);
  EXPECT_LT(max_error_deg, 3.0);
  options.initialisation.torso_hypotheses = 0;
  EXPECT_FALSE(options.Check().ok());
}

}  // namespace
}  // namespace sfsat
