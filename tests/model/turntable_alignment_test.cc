#include "tracker/model/turntable_alignment.h"

#include <gtest/gtest.h>

#include "core/geometry/rotation.h"
#include "tests/testing/turntable_test_scene.h"

namespace sfsat {
namespace {

using testing::RenderTurntable;
using testing::TurntableMotion;
using testing::TurntableObject;

struct Turntable {
  CameraRig rig = testing::TestRing(320, 240, 22.0, 6);
  std::vector<Rigid3d> truth;
  TurntableInput input;

  Turntable(int num_frames, double step_deg, const Eigen::Vector2d& axis) {
    for (int j = 0; j < num_frames; ++j) truth.push_back(TurntableMotion(j, step_deg, axis));
    input = RenderTurntable(TurntableObject(), rig, truth);
  }
  RigidFramePreparer Preparer() const {
    return [this](int index, std::vector<PackedCameraImage>* reuse) {
      const TurntableFrameImages& f = input.frames[index];
      RigidFrameOptions options;
      options.sfs.hull.voxel_size_m = 0.01;
      return PrepareRigidFrame(f.frame, f.rig, f.images_bgr, f.masks, options, reuse);
    };
  }
};

struct Errors {
  double max_rotation_deg = 0;
  double max_translation_mm = 0;
};

// Worst errors over the frames; translations at the object's centre.
Errors Score(const TurntableAlignment& a, const std::vector<Rigid3d>& truth, bool direct = false) {
  Errors e;
  const Eigen::Vector3d centre(0.0, 0.0, 1.0);
  for (size_t j = 0; j < truth.size(); ++j) {
    const Rigid3d& m =
        direct ? a.frames[j].direct_frame_from_reference : a.frames[j].frame_from_reference;
    e.max_rotation_deg =
        std::max(e.max_rotation_deg, RadToDeg(GeodesicAngleRad(m.rotation, truth[j].rotation)));
    e.max_translation_mm =
        std::max(e.max_translation_mm, 1e3 * (m * centre - truth[j] * centre).norm());
  }
  return e;
}

// Known motion about an off-centre axis (6 cm from the object's centre):
// recovered within 0.5 degrees and 2 mm (docs/algorithms.md §8; measured 0.33 deg
// and 0.8 mm at worst: a 30 cm object, one pixel is 4 mm at 3.5 m), before and
// after loop closure, with the loop's error reported.
TEST(AlignTurntable, RecoversAKnownMotionAboutAnOffCentreAxis) {
  const Turntable t(8, 25.0, Eigen::Vector2d(0.06, -0.04));
  TurntableAlignmentOptions options;
  auto aligned = AlignTurntable(8, t.Preparer(), options);
  ASSERT_TRUE(aligned.ok()) << aligned.message();
  ASSERT_EQ(aligned->frames.size(), 8u);
  EXPECT_EQ(aligned->neighbour_edges.size(), 6u);  // 1 -> 2 ... 6 -> 7
  ASSERT_TRUE(aligned->loop_edge.has_value());
  const Errors direct = Score(*aligned, t.truth, /*direct=*/true);
  const Errors final = Score(*aligned, t.truth);
  EXPECT_LT(direct.max_rotation_deg, 0.5);
  EXPECT_LT(direct.max_translation_mm, 2.0);
  EXPECT_LT(final.max_rotation_deg, 0.5);
  EXPECT_LT(final.max_translation_mm, 2.0);
  const LoopClosureReport& loop = aligned->loop_closure;
  EXPECT_TRUE(loop.applied);
  EXPECT_EQ(loop.num_edges, 7 + 6 + 1);
  EXPECT_LT(loop.loop_rotation_deg_before, 1.0);
  EXPECT_LE(loop.rms_edge_rotation_deg_after, loop.rms_edge_rotation_deg_before + 1e-9);
  ASSERT_TRUE(aligned->coarse_search.has_value());
  EXPECT_NEAR(aligned->coarse_search->candidates[aligned->coarse_search->best].final_yaw_deg, 25.0,
              1.0);
}

// A turntable fast enough (70 degrees per frame) that the first step does not
// converge from the identity: the coarse yaw search finds it (worst frame
// measured 0.53 deg: frames up to 210 degrees from the reference).
TEST(AlignTurntable, OnlyTheCoarseSearchFixesAWrongYawStart) {
  const Turntable t(4, 70.0, Eigen::Vector2d(0.03, 0.02));
  TurntableAlignmentOptions options;
  options.loop_closure.enabled = false;
  options.coarse_search.enabled = false;
  auto without = AlignTurntable(4, t.Preparer(), options);
  ASSERT_TRUE(without.ok()) << without.message();
  EXPECT_GT(Score(*without, t.truth).max_rotation_deg, 10.0);
  options.coarse_search.enabled = true;
  auto with = AlignTurntable(4, t.Preparer(), options);
  ASSERT_TRUE(with.ok()) << with.message();
  const Errors e = Score(*with, t.truth);
  EXPECT_LT(e.max_rotation_deg, 0.75);
  EXPECT_LT(e.max_translation_mm, 2.0);
  EXPECT_GT(with->coarse_search->ambiguity_ratio, 1.5);
}

// The paper's ablations run: forward term only, silhouettes only, no loop
// closure; each still lands near the truth here.
TEST(AlignTurntable, AblationsConverge) {
  const Turntable t(4, 20.0, Eigen::Vector2d(0.05, 0.0));
  for (int variant = 0; variant < 2; ++variant) {
    TurntableAlignmentOptions options;
    options.loop_closure.enabled = false;
    RigidAlignmentOptions& a = options.alignment;
    if (variant == 0) a.use_backward = false;
    if (variant == 1) a.use_color = false;
    auto aligned = AlignTurntable(4, t.Preparer(), options);
    ASSERT_TRUE(aligned.ok()) << variant << ": " << aligned.message();
    const Errors e = Score(*aligned, t.truth);
    EXPECT_LT(e.max_rotation_deg, 1.5) << "variant " << variant;
    EXPECT_LT(e.max_translation_mm, 8.0) << "variant " << variant;
    EXPECT_FALSE(aligned->loop_closure.applied);
    for (const TurntableFrameMotion& f : aligned->frames) {
      EXPECT_EQ(f.direct_frame_from_reference.rotation.coeffs(),
                f.frame_from_reference.rotation.coeffs());
    }
  }
}

TEST(AlignTurntable, RefusesFewerThanTwoFrames) {
  const Turntable t(2, 20.0, Eigen::Vector2d(0.0, 0.0));
  auto aligned = AlignTurntable(1, t.Preparer(), TurntableAlignmentOptions());
  EXPECT_NE(aligned.message().find("needs at least 2 frames, got 1"), std::string::npos)
      << aligned.message();
}

}  // namespace
}  // namespace sfsat
