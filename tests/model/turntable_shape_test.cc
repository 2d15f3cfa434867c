#include "tracker/model/turntable_shape.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/geometry/rotation.h"
#include "core/io/option_fields.h"
#include "tests/testing/turntable_test_scene.h"
#include "tracker/model/hull_refinement.h"

namespace sfsat {
namespace {

using testing::TurntableMotion;

struct Scene {
  CameraRig rig = testing::TestRing(320, 240, 22.0, 6);
  std::vector<Rigid3d> truth;
  TurntableInput input;
  explicit Scene(int num_frames) {
    for (int j = 0; j < num_frames; ++j) {
      truth.push_back(TurntableMotion(j, 45.0, Eigen::Vector2d(0.04, 0.03)));
    }
    input = testing::RenderTurntable(testing::TurntableObject(), rig, truth);
  }
};

TurntableShapeOptions SmallOptions() {
  TurntableShapeOptions options;
  options.refinement.voxel_size_m = 0.01;
  options.tolerant_max_missed_views = 2;
  options.warn_min_csps_per_frame = 50;
  return options;
}

TEST(BuildTurntableShape, AlignsCarvesAndColorsWithoutWarnings) {
  const Scene scene(8);
  std::vector<std::string> stages;
  ShapeProgress progress;
  progress.stage = [&](const std::string& m) { stages.push_back(m); };
  auto shape = BuildTurntableShape(scene.input, SmallOptions(), progress);
  ASSERT_TRUE(shape.ok()) << shape.message();
  EXPECT_EQ(stages.size(), 3u);
  for (size_t j = 0; j < scene.truth.size(); ++j) {
    EXPECT_LT(RadToDeg(GeodesicAngleRad(shape->alignment.frames[j].frame_from_reference.rotation,
                                        scene.truth[j].rotation)),
              0.5)
        << j;
  }
  EXPECT_EQ(shape->hull.num_views, 48);
  ASSERT_TRUE(shape->tolerant_hull.has_value());
  EXPECT_GE(shape->tolerant_hull->num_occupied_voxels, shape->hull.num_occupied_voxels);
  EXPECT_EQ(shape->surface.positions_m.size(), shape->hull.surface_voxels.size());
  EXPECT_GT(shape->coverage.mean_fraction, 0.97);
  EXPECT_EQ(shape->coverage.frame_mean.size(), 8u);
  EXPECT_GT(shape->reference_local_contrast, 0.05);
  EXPECT_TRUE(shape->warnings.empty()) << shape->warnings.front();
  const nlohmann::json config = OptionsToJson(SmallOptions());
  EXPECT_EQ(config["refinement"]["carving"], "conservative");
  EXPECT_EQ(config["tolerant_max_missed_views"], 2);
}

// The paper's ambiguous case, mildly: a subject with a tenth of the texture's
// contrast still aligns, and the summary says the color term is weak.
TEST(BuildTurntableShape, WarnsAboutAWeaklyTexturedSubject) {
  Scene scene(4);
  for (TurntableFrameImages& f : scene.input.frames) {
    for (cv::Mat& image : f.images_bgr) image.convertTo(image, -1, 0.1, 0.9 * 128);
  }
  auto shape = BuildTurntableShape(scene.input, SmallOptions());
  ASSERT_TRUE(shape.ok()) << shape.message();
  EXPECT_LT(shape->reference_local_contrast, 0.05);
  ASSERT_FALSE(shape->warnings.empty());
  EXPECT_NE(shape->warnings.front().find("nearly untextured subject"), std::string::npos)
      << shape->warnings.front();
}

// No texture at all (one color inside every silhouette): the few CSPs left
// sit where the smoothed image mixes in the background, the alignments
// disagree, and the summary says so twice; with a demand for more points the
// frames are refused with an error that names the frame.
TEST(BuildTurntableShape, AnUntexturedSubjectFailsLoudly) {
  Scene scene(3);
  for (TurntableFrameImages& f : scene.input.frames) {
    for (size_t k = 0; k < f.images_bgr.size(); ++k) {
      f.images_bgr[k].setTo(cv::Scalar(60, 120, 200), f.masks[k]);
    }
  }
  auto shape = BuildTurntableShape(scene.input, SmallOptions());
  ASSERT_TRUE(shape.ok()) << shape.message();
  std::string warnings;
  for (const std::string& w : shape->warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("nearly untextured subject"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("the alignments disagree"), std::string::npos) << warnings;
  TurntableShapeOptions demanding = SmallOptions();
  demanding.frames.min_points = 200;
  shape = BuildTurntableShape(scene.input, demanding);
  ASSERT_FALSE(shape.ok());
  EXPECT_NE(shape.message().find("frame 0: "), std::string::npos) << shape.message();
  EXPECT_NE(shape.message().find("colored surface points, at least 200 needed"), std::string::npos)
      << shape.message();
}

// A frame whose motion is 4 degrees off (of 6) carves the refined hull where it
// disagrees with the others: the hull fills less of the silhouettes.
TEST(ComputeSilhouetteCoverage, DropsWhenAMotionIsWrong) {
  const Scene scene(6);
  std::vector<std::vector<cv::Mat>> masks;
  for (const TurntableFrameImages& f : scene.input.frames) masks.push_back(f.masks);
  std::vector<Rigid3d> wrong = scene.truth;
  wrong[3] = Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(4.0), Eigen::Vector3d::UnitZ())),
                     Eigen::Vector3d::Zero()) *
             wrong[3];
  double mean[2];
  for (int w = 0; w < 2; ++w) {
    auto views = RefinementViews(scene.rig, masks, w ? wrong : scene.truth);
    ASSERT_TRUE(views.ok());
    VisualHullOptions options;
    options.voxel_size_m = 0.01;
    auto hull = CarveVisualHull(*views, options);
    ASSERT_TRUE(hull.ok());
    const SilhouetteCoverage coverage = ComputeSilhouetteCoverage(*hull, *views, 6, 2);
    ASSERT_EQ(coverage.frame_mean.size(), 6u);
    EXPECT_GE(coverage.min_fraction, 0.0);
    EXPECT_LE(coverage.min_fraction, coverage.mean_fraction);
    mean[w] = coverage.mean_fraction;
  }
  // Measured 0.9937 and 0.9857: a weak but clear signal.
  EXPECT_GT(mean[0], 0.97);
  EXPECT_LT(mean[1], mean[0] - 0.005);
}

}  // namespace
}  // namespace sfsat
