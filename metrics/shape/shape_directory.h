// Reading the output directory of `sfsat model shape` (docs/shape_format.md)
// for scoring: the per-frame motions, the refined hulls as occupancy grids and
// the colored surface points. Metrics meets the modeling stage only through
// this format. Errors name the file and what is wrong.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"
#include "metrics/shape/voxel_grid_view.h"

namespace sfsat {

struct ShapeMotionRow {
  int frame = 0;                        // index in the sequence
  Rigid3d frame_from_reference;         // final (after loop closure)
  Rigid3d direct_frame_from_reference;  // the direct alignment to the reference
  double final_cost = 0;
  int lm_iterations = 0;
};

struct ShapeDirectory {
  std::string dir;
  std::vector<ShapeMotionRow> motions;  // motions[0] is the reference frame
  OccupancyGrid hull;
  std::optional<OccupancyGrid> tolerant_hull;
  std::vector<Eigen::Vector3d> surface_points_m;  // shape.ply
  std::vector<Eigen::Vector3d> surface_colors_rgb;
  std::vector<int> surface_num_views;
  nlohmann::json summary;  // summary.json
  nlohmann::json config;   // config.json
};

StatusOr<ShapeDirectory> ReadShapeDirectory(const std::string& dir);

}  // namespace sfsat
