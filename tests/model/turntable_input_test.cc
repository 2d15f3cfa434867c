#include "tracker/model/turntable_input.h"

#include <gtest/gtest.h>

#include "tests/testing/turntable_test_scene.h"
#include "tracker/model/turntable_shape.h"

namespace sfsat {
namespace {

TurntableInput TwoFrames() {
  const CameraRig rig = testing::TestRing(80, 60, 22.0, 3);
  return testing::RenderTurntable(testing::TurntableObject(), rig,
                                  {Rigid3d(), testing::TurntableMotion(1, 20.0, {0, 0})});
}

TEST(ValidateTurntableInput, AcceptsAGoodSequence) {
  EXPECT_TRUE(ValidateTurntableInput(TwoFrames()).ok());
}

TEST(ValidateTurntableInput, OneFrameIsAnError) {
  TurntableInput input = TwoFrames();
  input.frames.pop_back();
  EXPECT_EQ(ValidateTurntableInput(input).message(),
            "a turntable sequence needs at least 2 frames (the subject must turn), got 1");
}

TEST(ValidateTurntableInput, AnEmptySilhouetteNamesTheFileAndCamera) {
  TurntableInput input = TwoFrames();
  input.frames[1].masks[2].setTo(0);
  EXPECT_EQ(ValidateTurntableInput(input).message(),
            "frame 1, camera 'cam02', mask: the silhouette is empty (no foreground pixel)");
  input.frames[1].mask_paths = {"seq/masks/cam00/000001.png", "seq/masks/cam01/000001.png",
                                "seq/masks/cam02/000001.png"};
  EXPECT_EQ(ValidateTurntableInput(input).message(),
            "seq/masks/cam02/000001.png (frame 1, camera 'cam02'): the silhouette is empty (no "
            "foreground pixel)");
}

TEST(ValidateTurntableInput, CamerasThatDifferBetweenFramesAreErrors) {
  TurntableInput input = TwoFrames();
  input.frames[1].rig.cameras[1].cam_from_world.translation.x() += 0.01;
  EXPECT_EQ(ValidateTurntableInput(input).message(),
            "frame 1, camera 'cam01': differs from frame 0's camera 'cam01' (the cameras must stay "
            "put while the turntable turns)");
  input = TwoFrames();
  input.frames[1].rig.cameras.pop_back();
  EXPECT_EQ(ValidateTurntableInput(input).message(),
            "frame 1: 2 cameras, frame 0 has 3 (the cameras must not change)");
}

TEST(ValidateTurntableInput, AMaskOfTheWrongSizeIsAnError) {
  TurntableInput input = TwoFrames();
  input.frames[0].masks[0] = cv::Mat::zeros(10, 10, CV_8UC1);
  EXPECT_EQ(ValidateTurntableInput(input).message(),
            "frame 0, camera 'cam00', mask: expected an 8-bit mask of 80x60");
}

TEST(TurntableShapeOptions, AZeroVoxelSizeIsAnError) {
  TurntableShapeOptions options;
  options.refinement.voxel_size_m = 0;
  EXPECT_EQ(options.Check().message(),
            "refinement: voxel_size_m: expected a value in (0, 10] metres, got "
            "0.000000");
  EXPECT_NE(BuildTurntableShape(TwoFrames(), options).message().find("voxel_size_m"),
            std::string::npos);
}

}  // namespace
}  // namespace sfsat
