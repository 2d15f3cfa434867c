// Scoring the body shape of `sfsat model shape` against ground truth (what
// `sfsat eval shape` reports, DESIGN.md §7 modeling):
//  - the recovered motions (final and direct alignments) against the true
//    turntable motion (turntable_motion_errors.h), and the loop-closure errors
//    the run reported;
//  - the refined hull, the tolerant hull when there is one, and, side by side,
//    the single-frame hull of the reference frame at the same voxel size and
//    carving: IoU with the voxelised true solid, Chamfer (mean, median, p95,
//    both ways), the fraction of the true surface inside (strict and within
//    half a voxel), each against the true surface of the reference frame
//    (hull_evaluation.h);
//  - the colors of the shape's points (shape.ply) and of the single-frame hull's
//    surface voxels against the true surface colors (csp_metrics.h).
// Inputs in metres and RGB [0, 1].
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/util/status.h"
#include "metrics/shape/csp_metrics.h"
#include "metrics/shape/hull_evaluation.h"
#include "metrics/shape/shape_directory.h"
#include "metrics/shape/triangle_mesh.h"
#include "metrics/shape/turntable_motion_errors.h"

namespace sfsat {

// A hull to score: its occupancy, surface points and (optional) their colors.
struct ScoredHullInput {
  VoxelGridView hull;
  std::vector<Eigen::Vector3d> surface_points_m;
  std::vector<Eigen::Vector3d> surface_colors_rgb;  // empty: no color metrics
};

struct ScoredHull {
  HullEvaluation shape;
  bool has_colors = false;
  CspMetrics colors;  // the surface points' colors against the true surface
};

struct TurntableShapeEvaluationInput {
  const ShapeDirectory* shape = nullptr;
  // The true motions of shape->motions' frames from the reference frame.
  std::vector<Rigid3d> true_motions;
  // The true surface at the reference frame.
  const TriangleMesh* reference_mesh = nullptr;
  // The single-frame hull of the reference frame (the baseline).
  ScoredHullInput single_frame;
};

struct TurntableShapeEvaluation {
  MotionErrors motion;                                 // final motions
  MotionErrors direct_motion;                          // direct alignments (no loop closure)
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  // where translations are measured
  ScoredHull refined;
  std::optional<ScoredHull> tolerant;
  ScoredHull single_frame;
  double time_s = 0;
};

StatusOr<TurntableShapeEvaluation> EvaluateTurntableShape(
    const TurntableShapeEvaluationInput& input, const HullEvaluationOptions& options = {});

// metrics.json: {"motion": {...}, "direct_motion": {...}, "loop_closure": {...
// from summary.json}, "refined" / "tolerant" / "single_frame": {IoU, Chamfer,
// inside, colors}, "warnings": [... from summary.json]}.
nlohmann::json TurntableShapeEvaluationToJson(const TurntableShapeEvaluation& evaluation,
                                              const ShapeDirectory& shape);

// The printed table: motion rows, then the hulls side by side.
std::string TurntableShapeEvaluationTable(const TurntableShapeEvaluation& evaluation,
                                          const ShapeDirectory& shape, const std::string& title);

}  // namespace sfsat
