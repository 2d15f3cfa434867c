// Running the shape-from-silhouette evaluation of one frame: the work behind
// `sfsat eval hull`, shared with `sfsat demo`.
//
// Builds the visual hull, bounding edges and CSPs of the frame with the tracker's
// SFS pipeline (which reads only images, masks and calibration), loads the
// reference surface of that frame from gt/, and scores hull IoU, Chamfer, the
// fraction of the surface inside the hull and CSP accuracy.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "apps/pipeline/hull_run_options.h"
#include "core/util/status.h"

namespace sfsat {

struct EvalHullOptions {
  std::string sequence;
  std::string output;  // optional
  int frame = 0;
  OptionSources options;  // HullRunOptions keys (apps/pipeline/hull_run_options.h)
  std::string mesh;       // explicit reference mesh (already posed at the frame)
  double mesh_spacing_mm = 2.0;
  double inside_tolerance_voxels = 0.5;
  bool force = false;  // replace a non-empty output that is not a hull evaluation
};

struct HullEvaluationRun {
  nlohmann::json metrics;  // as written to metrics.json
  std::string table;       // the human-readable table
};

// With options.output set, writes metrics.json and summary.json there.
StatusOr<HullEvaluationRun> RunHullEvaluation(const EvalHullOptions& options);

}  // namespace sfsat
