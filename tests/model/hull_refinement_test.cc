#include "tracker/model/hull_refinement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/testing/turntable_test_scene.h"

namespace sfsat {
namespace {

using testing::RenderTurntable;
using testing::Scene;
using testing::TurntableMotion;

// A sphere turned about an off-centre axis, 4 cameras, 12 frames 30 degrees apart.
struct KnownSolid {
  Scene scene = Scene{{{Eigen::Vector3d(0.03, -0.02, 1.0), 0.25}}, {}};
  CameraRig rig = testing::TestRing(200, 150, 22.0, 4);
  std::vector<Rigid3d> motions;
  TurntableInput input;
  std::vector<std::vector<cv::Mat>> masks;

  explicit KnownSolid(int num_frames) {
    for (int j = 0; j < num_frames; ++j) {
      motions.push_back(TurntableMotion(j, 30.0, Eigen::Vector2d(0.05, 0.02)));
    }
    input = RenderTurntable(scene, rig, motions);
    for (const TurntableFrameImages& f : input.frames) masks.push_back(f.masks);
  }
  double TrueVolume() const { return 4.0 / 3.0 * M_PI * std::pow(0.25, 3); }
};

VisualHullOptions Carving(CarvingMode mode, double margin_px) {
  VisualHullOptions o;
  o.voxel_size_m = 0.01;
  o.carving = mode;
  o.conservative_margin_px = margin_px;
  return o;
}

TEST(RefinementViews, ComposeEachCameraWithItsFramesMotion) {
  const KnownSolid solid(3);
  auto views = RefinementViews(solid.rig, solid.masks, solid.motions);
  ASSERT_TRUE(views.ok()) << views.message();
  ASSERT_EQ(views->size(), 12u);
  // View j * K + k sees a reference point X where camera k sees M_j X.
  const Eigen::Vector3d x(0.1, 0.2, 1.1);
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 4; ++k) {
      const auto a = (*views)[j * 4 + k].camera.Project(x);
      const auto b = solid.rig.cameras[k].Project(solid.motions[j] * x);
      ASSERT_TRUE(a && b);
      EXPECT_NEAR((*a - *b).norm(), 0.0, 1e-9);
      EXPECT_EQ((*views)[j * 4 + k].mask.data, solid.masks[j][k].data);
    }
  }
}

TEST(RefinementViews, CountsThatDisagreeAreErrors) {
  const KnownSolid solid(2);
  std::vector<Rigid3d> one_motion = {solid.motions[0]};
  EXPECT_NE(RefinementViews(solid.rig, solid.masks, one_motion)
                .message()
                .find("2 frames of masks but 1 motions"),
            std::string::npos);
  std::vector<std::vector<cv::Mat>> short_masks = solid.masks;
  short_masks[1].pop_back();
  EXPECT_NE(RefinementViews(solid.rig, short_masks, solid.motions)
                .message()
                .find("frame 1 has 3 masks, the rig 4 cameras"),
            std::string::npos);
}

// More frames only remove voxels, the volume approaches the sphere's, and the
// refined hull is far tighter than one frame's.
TEST(RefineVisualHull, ShrinksMonotonicallyTowardsTheExactVolume) {
  const KnownSolid solid(12);
  double previous = std::numeric_limits<double>::infinity();
  double single = 0;
  for (int frames : {1, 2, 4, 12}) {
    const std::vector<std::vector<cv::Mat>> masks(solid.masks.begin(),
                                                  solid.masks.begin() + frames);
    const std::vector<Rigid3d> motions(solid.motions.begin(), solid.motions.begin() + frames);
    VisualHullOptions options = Carving(CarvingMode::kVoxelCentre, 0.0);
    // One search region for all, so the grids nest.
    options.bounding_box =
        Eigen::AlignedBox3d(Eigen::Vector3d(-0.4, -0.4, 0.6), Eigen::Vector3d(0.4, 0.4, 1.4));
    auto hull = RefineVisualHull(solid.rig, masks, motions, options);
    ASSERT_TRUE(hull.ok()) << hull.message();
    EXPECT_LE(hull->num_occupied_voxels * 1.0, previous);
    previous = static_cast<double>(hull->num_occupied_voxels);
    if (frames == 1) single = hull->volume_m3;
    if (frames == 12) {
      // Measured at 10 mm: 1.18 of the true volume with one frame, 0.983 with 12.
      EXPECT_NEAR(hull->volume_m3 / solid.TrueVolume(), 1.0, 0.03);
      EXPECT_LT(hull->volume_m3, 0.9 * single);
    }
  }
}

// With exact motions the conservative hull (0.5 px margin) contains the sphere:
// every surface point lies in an occupied voxel.
TEST(RefineVisualHull, ConservativeHullContainsTheSolid) {
  const KnownSolid solid(12);
  auto hull = RefineVisualHull(solid.rig, solid.masks, solid.motions,
                               Carving(CarvingMode::kConservative, 0.5));
  ASSERT_TRUE(hull.ok()) << hull.message();
  for (const Eigen::Vector3d& p : solid.scene.SurfaceSamples(2000)) {
    ASSERT_TRUE(hull->grid.OccupiedAt(p)) << p.transpose();
  }
  // About one voxel of fat (measured 1.13 of the true volume at 10 mm).
  EXPECT_GT(hull->volume_m3, solid.TrueVolume());
  EXPECT_LT(hull->volume_m3, 1.2 * solid.TrueVolume());
}

}  // namespace
}  // namespace sfsat
