#include "tracker/model/shape_output.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/geometry/rotation.h"
#include "core/io/output_folder.h"
#include "metrics/shape/shape_directory.h"
#include "tests/testing/turntable_test_scene.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

// What the writer writes, the metrics' reader reads back: the motions (to
// float text precision), the hulls voxel for voxel, the shape's points.
TEST(WriteTurntableShape, RoundTripsThroughTheMetricsReader) {
  const CameraRig rig = testing::TestRing(240, 180, 22.0, 6);
  std::vector<Rigid3d> truth;
  for (int j = 0; j < 4; ++j) truth.push_back(testing::TurntableMotion(j, 30.0, {0.03, 0.0}));
  const TurntableInput input = testing::RenderTurntable(testing::TurntableObject(), rig, truth);
  TurntableShapeOptions options;
  options.refinement.voxel_size_m = 0.01;
  options.tolerant_max_missed_views = 1;
  options.warn_min_csps_per_frame = 50;
  auto shape = BuildTurntableShape(input, options);
  ASSERT_TRUE(shape.ok()) << shape.message();
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/shape_output_round_trip";
  fs::remove_all(dir);
  ShapeOutputOptions output;
  output.sequence = "analytic turntable";
  ASSERT_TRUE(WriteTurntableShape(dir, *shape, options, output).ok());
  for (const char* file : {"motions.csv", "shape.ply", "hull.ply", "hull_tolerant.ply",
                           "csps_aligned.ply", "alignment.png", "summary.json", "config.json"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + file)) << file;
  }
  auto read = ReadShapeDirectory(dir);
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_EQ(read->motions.size(), 4u);
  for (size_t j = 0; j < 4; ++j) {
    const TurntableFrameMotion& f = shape->alignment.frames[j];
    EXPECT_EQ(read->motions[j].frame, f.frame);
    EXPECT_LT(GeodesicAngleRad(read->motions[j].frame_from_reference.rotation,
                               f.frame_from_reference.rotation),
              1e-12);
    EXPECT_EQ(read->motions[j].frame_from_reference.translation,
              f.frame_from_reference.translation);
    EXPECT_LT(GeodesicAngleRad(read->motions[j].direct_frame_from_reference.rotation,
                               f.direct_frame_from_reference.rotation),
              1e-12);
  }
  EXPECT_EQ(read->hull.geometry.dims, shape->hull.grid.dims);
  EXPECT_EQ(read->hull.occupancy, shape->hull.grid.occupancy);
  ASSERT_TRUE(read->tolerant_hull.has_value());
  EXPECT_EQ(read->tolerant_hull->occupancy, shape->tolerant_hull->grid.occupancy);
  ASSERT_EQ(read->surface_points_m.size(), shape->surface.positions_m.size());
  EXPECT_LT((read->surface_points_m[7] - shape->surface.positions_m[7]).norm(), 1e-6);
  EXPECT_EQ(read->surface_num_views[7], shape->surface.num_views[7]);
  EXPECT_EQ(read->summary["sequence"], "analytic turntable");
  EXPECT_EQ(read->config["options"]["refinement"]["voxel_size_m"], 0.01);
}

TEST(ReadShapeDirectory, NamesTheMissingOrWrongFile) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/shape_output_hostile";
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_EQ(ReadShapeDirectory(dir).message(), dir + "/summary.json: cannot open");
  std::ofstream(dir + "/summary.json") << "{\"format\": \"sfsat-track\"}";
  // Without the completion marker the folder is incomplete, whatever it holds.
  EXPECT_EQ(ReadShapeDirectory(dir).message(),
            dir +
                ": incomplete shape folder (no valid sfsat_output.json: its writer did not "
                "finish); write it again");
  ASSERT_TRUE(WriteOutputMarker(dir, "shape").ok());
  std::ofstream(dir + "/config.json") << "{}";
  EXPECT_NE(ReadShapeDirectory(dir).message().find(
                "summary.json: format: expected \"sfsat-turntable-shape\""),
            std::string::npos);
  std::ofstream(dir + "/summary.json") << "{\"format\": \"sfsat-turntable-shape\"}";
  std::ofstream(dir + "/motions.csv") << "frame,rx\n0,0\n";
  EXPECT_NE(ReadShapeDirectory(dir).message().find("motions.csv"), std::string::npos)
      << ReadShapeDirectory(dir).message();
}

}  // namespace
}  // namespace sfsat
