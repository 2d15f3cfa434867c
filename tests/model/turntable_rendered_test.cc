// The body shape stage on a rendered turntable of the default avatar (small:
// 6 cameras at 320x240, 6 frames 30 degrees apart about an axis 4 cm off the
// body): the motions come back within the tolerance of that resolution, against
// the renderer's ground truth, and the refined hull is tighter than one frame's.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/geometry/rotation.h"
#include "core/ground_truth/ground_truth.h"
#include "renderer/avatar/procedural_avatar.h"
#include "renderer/sequence/render_sequence.h"
#include "scenarios/protocol/modeling_protocol.h"
#include "tracker/model/turntable_shape.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

void RenderSmallTurntable(const std::string& dir) {
  auto avatar = MakeProceduralAvatar(ProceduralAvatarParams());
  ASSERT_TRUE(avatar.ok()) << avatar.message();
  ProtocolMotionSpec spec;
  spec.exercise = "turntable";
  spec.num_frames = 6;
  spec.deg_per_frame = 30.0;
  spec.axis_offset_m = 0.04;
  auto poses = GenerateProtocolMotion(spec, avatar->skeleton);
  ASSERT_TRUE(poses.ok()) << poses.message();
  RingRigOptions rig;
  rig.num_cameras = 6;
  rig.width = 320;
  rig.height = 240;
  SequenceInfo info;
  info.scenario = "turntable_rendered_test";
  SequenceRenderOptions render;
  render.contact_sheet_frame = -2;
  render.posed_mesh_every = 0;
  render.show_progress = false;
  auto rendered =
      RenderSequence(*avatar, MakeRingRig(rig), *poses,
                     SkeletonPose::Rest(avatar->skeleton.num_joints()), info, dir, render);
  ASSERT_TRUE(rendered.ok()) << rendered.message();
}

TEST(TurntableRendered, RecoversTheMotionsOfTheDefaultAvatar) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/turntable_rendered";
  fs::remove_all(dir);
  RenderSmallTurntable(dir);
  if (HasFatalFailure()) return;
  auto reader = SequenceReader::Open(dir);
  ASSERT_TRUE(reader.ok()) << reader.message();
  auto input = ReadTurntableInput(*reader, {}, 2);
  ASSERT_TRUE(input.ok()) << input.message();
  TurntableShapeOptions options;
  options.refinement.voxel_size_m = 0.01;
  auto shape = BuildTurntableShape(*input, options);
  ASSERT_TRUE(shape.ok()) << shape.message();
  EXPECT_TRUE(shape->warnings.empty()) << shape->warnings.front();

  auto gt = ReadGroundTruthTables(dir + "/gt");
  ASSERT_TRUE(gt.ok()) << gt.message();
  const Rigid3d reference = gt->frames[0].part_motion[0];
  const Eigen::Vector3d centre = shape->alignment.reference_centroid_m;
  double rotation_sq = 0, translation_sq = 0;
  for (int j = 0; j < 6; ++j) {
    const Rigid3d truth = gt->frames[j].part_motion[0] * reference.Inverse();
    const Rigid3d& m = shape->alignment.frames[j].frame_from_reference;
    const double r = RadToDeg(GeodesicAngleRad(m.rotation, truth.rotation));
    const double t = 1e3 * (m * centre - truth * centre).norm();
    EXPECT_LT(r, 0.5) << "frame " << j;
    EXPECT_LT(t, 3.0) << "frame " << j;
    rotation_sq += r * r;
    translation_sq += t * t;
  }
  // One pixel is 8.5 mm at the subject: the full-size targets scale by ~2.
  EXPECT_LT(std::sqrt(rotation_sq / 6), 0.3);
  EXPECT_LT(std::sqrt(translation_sq / 6), 2.0);

  HullPipelineOptions single;
  single.hull = options.refinement;
  single.compute_edges = single.compute_csps = single.color_surface_voxels = false;
  auto one_frame = ComputeFrameHull(*reader, 0, single);
  ASSERT_TRUE(one_frame.ok()) << one_frame.message();
  EXPECT_LT(shape->hull.volume_m3, 0.95 * one_frame->hull.volume_m3);
}

}  // namespace
}  // namespace sfsat
