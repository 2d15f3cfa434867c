#include "metrics/shape/turntable_shape_evaluation.h"

#include <gtest/gtest.h>

#include "metrics/shape/mesh_inside.h"
#include "tests/testing/test_meshes.h"

namespace sfsat {
namespace {

// A box scored against itself voxelised: the refined hull is the exact
// voxelisation, the single-frame hull one voxel fatter; the refined one wins on
// IoU, the fat one contains the surface, the motions are exact, the table shows
// both columns.
TEST(EvaluateTurntableShape, ScoresHullsSideBySide) {
  const TriangleMesh box = testing::MakeBox(Eigen::Vector3d(-0.097, -0.103, 0.803),
                                            Eigen::Vector3d(0.104, 0.151, 1.196));
  VoxelGridGeometry geometry;
  geometry.origin_m = Eigen::Vector3d(-0.2, -0.2, 0.7);
  geometry.voxel_size_m = 0.01;
  geometry.dims = Eigen::Vector3i(40, 40, 60);
  auto exact = VoxelizeMesh(box, geometry);
  ASSERT_TRUE(exact.ok()) << exact.message();
  OccupancyGrid fat = *exact;
  for (int z = 1; z + 1 < 60; ++z)
    for (int y = 1; y + 1 < 40; ++y)
      for (int x = 1; x + 1 < 40; ++x) {
        bool near = false;
        for (int d = 0; d < 3; ++d) {
          for (int s = -1; s <= 1; s += 2) {
            Eigen::Vector3i v(x, y, z);
            v[d] += s;
            near = near || exact->occupancy[geometry.Index(v.x(), v.y(), v.z())] != 0;
          }
        }
        if (near) fat.occupancy[geometry.Index(x, y, z)] = 1;
      }
  const auto surface_of = [&](const OccupancyGrid& g) {
    std::vector<Eigen::Vector3d> points;
    for (int z = 1; z + 1 < 60; ++z)
      for (int y = 1; y + 1 < 40; ++y)
        for (int x = 1; x + 1 < 40; ++x) {
          if (!g.occupancy[geometry.Index(x, y, z)]) continue;
          if (!g.occupancy[geometry.Index(x + 1, y, z)] ||
              !g.occupancy[geometry.Index(x - 1, y, z)] ||
              !g.occupancy[geometry.Index(x, y + 1, z)] ||
              !g.occupancy[geometry.Index(x, y - 1, z)] ||
              !g.occupancy[geometry.Index(x, y, z + 1)] ||
              !g.occupancy[geometry.Index(x, y, z - 1)]) {
            points.push_back(geometry.Centre(x, y, z));
          }
        }
    return points;
  };
  ShapeDirectory shape;
  shape.hull = *exact;
  shape.surface_points_m = surface_of(*exact);
  shape.motions.resize(2);
  shape.motions[1].frame = 4;
  shape.summary = {{"loop_closure", {{"applied", true}, {"loop_rotation_deg_before", 1.5}}},
                   {"warnings", {"a warning"}}};
  TurntableShapeEvaluationInput input;
  input.shape = &shape;
  input.true_motions = {Rigid3d(), Rigid3d()};
  input.reference_mesh = &box;
  input.single_frame.hull = fat.View();
  input.single_frame.surface_points_m = surface_of(fat);
  HullEvaluationOptions options;
  options.mesh_sampling.spacing_m = 0.005;
  auto e = EvaluateTurntableShape(input, options);
  ASSERT_TRUE(e.ok()) << e.message();
  EXPECT_EQ(e->motion.rotation_max_deg, 0.0);
  EXPECT_FALSE(e->tolerant.has_value());
  EXPECT_GT(e->refined.shape.iou.iou, e->single_frame.shape.iou.iou);
  EXPECT_GT(e->refined.shape.iou.iou, 0.99);
  EXPECT_GT(e->single_frame.shape.inside.strict_inside_fraction, 0.99);
  EXPECT_LT(e->refined.shape.inside.strict_inside_fraction,
            e->single_frame.shape.inside.strict_inside_fraction);
  const nlohmann::json j = TurntableShapeEvaluationToJson(*e, shape);
  EXPECT_EQ(j["loop_closure"]["loop_rotation_deg_before"], 1.5);
  EXPECT_TRUE(j.contains("single_frame"));
  const std::string table = TurntableShapeEvaluationTable(*e, shape, "box");
  EXPECT_NE(table.find("refined  single frame"), std::string::npos) << table;
  EXPECT_NE(table.find("loop closure error before"), std::string::npos) << table;
  EXPECT_NE(table.find("warning: a warning"), std::string::npos) << table;
}

}  // namespace
}  // namespace sfsat
