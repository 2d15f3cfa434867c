// The output directory of `sfsat model shape` (docs/shape_format.md):
//   motions.csv        per frame: the motion from the reference frame (final and
//                      direct alignment), cost, iterations, visible points
//   shape.ply          surface voxel centres of the refined hull with outward
//                      normals and colors (label num_views)
//   hull.ply           centres of the refined hull's occupied voxels
//   hull_tolerant.ply  the same for the tolerant hull (when carved)
//   csps_aligned.ply   every frame's CSPs mapped into the reference frame,
//                      colored by frame (label frame)
//   alignment.png      CSPs before / after alignment (alignment_picture.h)
//   summary.json       counts, timings, loop closure, self-checks, warnings,
//                      the hulls' grids
//   config.json        the effective options and the input
// The metrics read it back (metrics/shape/shape_directory.h) through this
// format only.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/util/status.h"
#include "tracker/model/turntable_shape.h"

namespace sfsat {

inline constexpr const char* kShapeFormatName = "sfsat-turntable-shape";
inline constexpr int kShapeFormatVersion = 1;
// The header line of motions.csv.
inline constexpr const char* kMotionsCsvHeader =
    "frame,aa_x_rad,aa_y_rad,aa_z_rad,t_x_m,t_y_m,t_z_m,direct_aa_x_rad,direct_aa_y_rad,"
    "direct_aa_z_rad,direct_t_x_m,direct_t_y_m,direct_t_z_m,initial_cost,final_cost,"
    "lm_iterations,outer_iterations,forward_visible,backward_visible,num_csps,num_points";

struct ShapeOutputOptions {
  bool binary_ply = true;
  // Recorded in config.json and summary.json.
  std::string sequence;
  nlohmann::json provenance;  // command line, commit
};

// Counts, timings, loop closure, coarse search, coverage and warnings.
nlohmann::json TurntableShapeSummaryJson(const TurntableShape& shape);

// Writes every file above into dir (created when missing).
Status WriteTurntableShape(const std::string& dir, const TurntableShape& shape,
                           const TurntableShapeOptions& options, const ShapeOutputOptions& output);

}  // namespace sfsat
