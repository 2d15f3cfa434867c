// The twist search (tracker/track/limb_twist_search.h) acting on a rendered frame.
// The default avatar stands in the reference pose, whose arms are straight (8
// cameras, 320x240); the tracker starts with the left arm turned about its own
// shoulder-to-wrist line, which leaves its outline almost unchanged. Plain LM
// stays in that wrong basin (checked below, so the test keeps exercising one);
// with the twist search the straightened, rotated candidates find the side that
// matches the colors, the limb is re-aligned from it and the frame is flagged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/tracker/track_first_frame.h"
#include "tracker/track/kinematic_chain.h"
#include "tracker/track/limb_twist_search.h"
#include "tracker/track/sequence_tracker.h"

namespace sfsat {
namespace {

// The start's rotation of the left arm about its line (degrees).
constexpr double kTwistDeg = 90.0;

class TwistSearchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_fixtures::PerTestDirectory("track_twist_search");
    const Status rendered = testing_fixtures::RenderReferencePoseFrame("track_twist_search", dir_);
    ASSERT_TRUE(rendered.ok()) << rendered.message();
  }
  // Tracks frame 0 from the reference state with the left arm turned by twist_deg
  // about its line; the largest part rotation error (deg; the truth is the
  // reference state, the frame being the model's own) goes to *max_part_error_deg.
  TrackFrameRecord TrackFromTwistedArm(bool search, double twist_deg, double* max_part_error_deg) {
    const auto loaded = testing_fixtures::LoadOracleModelAndChain(dir_);
    if (!loaded) return {};
    const ArticulatedModel* model = &loaded->model;
    const KinematicChain* chain = &loaded->chain;
    const std::vector<TwistLimb> limbs = FindTwistLimbs(*model, *chain);
    const auto left = std::find_if(limbs.begin(), limbs.end(),
                                   [](const TwistLimb& l) { return l.role == "left_shoulder"; });
    EXPECT_NE(left, limbs.end()) << "no left arm limb in the oracle model";
    if (left == limbs.end()) return {};
    EXPECT_EQ(limbs.size(), 4u) << "two arms and two legs";
    TrackerOptions options;
    options.collision_remedy = false;  // not a collision: the twist search alone
    options.twist_search.enabled = search;
    options.initial_state =
        TwistLimbState(*left, std::vector<double>(chain->num_dof(), 0.0), twist_deg * M_PI / 180.0);
    return testing_fixtures::TrackFirstFrame(*model, options, dir_, max_part_error_deg);
  }
  std::string dir_;
};

TEST_F(TwistSearchTest, PlainAlignmentKeepsTheWrongTwist) {
  double error_deg = 0;
  const TrackFrameRecord record = TrackFromTwistedArm(false, kTwistDeg, &error_deg);
  EXPECT_EQ(record.status, TrackFrameStatus::kOk);
  EXPECT_GT(error_deg, 30.0) << "LM recovered the twist by itself: the test no longer "
                                "exercises a wrong basin";
}

TEST_F(TwistSearchTest, TheSearchRecoversTheTwist) {
  double error_deg = 0;
  const TrackFrameRecord record = TrackFromTwistedArm(true, kTwistDeg, &error_deg);
  EXPECT_EQ(record.status, TrackFrameStatus::kReinitialised);
  EXPECT_LT(error_deg, 2.0);
}

}  // namespace
}  // namespace sfsat
