// Plots of a tracking evaluation (metrics/track/track_evaluation.h), in the manner of
// Cheung et al. Part II Figure 11: one small panel per tracked DOF over the frames,
// the ground truth solid, the estimate dashed; angles in degrees (ball joints:
// angle-axis components of the joint rotation in the model's reference world axes;
// hinges: the angle about the hinge axis), torso translation (of its pivot) in mm.
//
// WriteTrackPlots writes into a directory:
//   <block>.svg        one figure per DOF block (torso, left_shoulder, left_elbow, ...)
//   joint_angles.svg   every DOF in one figure
//   errors.svg         geodesic error per joint, torso pivot error, MPJPE and PA-MPJPE
#pragma once

#include <string>
#include <vector>

#include "core/util/status.h"
#include "metrics/track/track_evaluation.h"
#include "reports/plots/line_plot.h"

namespace sfsat {

inline constexpr const char* kTruthColor = "#222222";
inline constexpr const char* kEstimateColor = "#d62728";

// One panel per DOF of `block` (every DOF when block is empty): "true" solid,
// "estimated" dashed, x = frame number.
std::vector<PlotPanel> DofPanels(const TrackEvaluation& evaluation, const std::string& block);
// Geodesic error per rotation block, torso pivot error, MPJPE and PA-MPJPE per frame.
std::vector<PlotPanel> ErrorPanels(const TrackEvaluation& evaluation);

// Writes the files above into dir (created); returns their paths.
StatusOr<std::vector<std::string>> WriteTrackPlots(const TrackEvaluation& evaluation,
                                                   const std::string& dir);

}  // namespace sfsat
