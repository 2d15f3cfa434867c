// Tracking metrics (metrics/track/track_evaluation.h) as JSON and as a short table.
//
// JSON (keys carry their units, docs/design.md, Conventions; sections flat where they can be, so a
// value is addressable as section.key or section.<name>.key):
//   "frames": [tracked frame numbers],
//   "summary": {num_frames, joint_geodesic_{rms,mean,median,max}_deg (all joints, all
//     frames), joint_representable_{rms,mean,median,max}_deg (hinge |flexion|, ball
//     swing), torso_geodesic_{rms,max}_deg, torso_pivot_error_{mean,max}_mm,
//     mpjpe_{mean,median,max}_mm, pa_mpjpe_{mean,median,max}_mm, num_lost_intervals,
//     num_lost_frames},
//   "rotation": {<role>: {type, geodesic_{rms,mean,median,max}_deg, geodesic_deg: [per frame],
//     representable_{...}_deg; hinge: flexion_error_{...}_deg, flexion_error_deg: [...],
//     off_axis_truth_{...}_deg, off_axis_truth_deg: [...], off_axis_error_{...}_deg;
//     ball: swing_error_{...}_deg, swing_error_deg: [...], twist_error_{...}_deg,
//     twist_error_deg: [...]}} (the torso under its block name),
//   "dof": {<dof name>: {block, unit, error_{rms,mean,mean_abs,max}_<unit>}},
//   "torso_pivot": {error_{mean,median,max}_mm, error_mm: [per frame]},
//   "position": {<role>: {error_{mean,median,max}_mm}}, "unmatched_roles": [...],
//   "mpjpe": {mean_mm, median_mm, max_mm, per_frame_mm: [...]}, "pa_mpjpe": {...},
//   "lost": {<limb>: {roles, num_lost_frames, intervals: [{first_frame, last_frame,
//     num_frames, recovery_frame (null when never recovered)}]}},
//   "floor": null (not computed) or the sections summary, rotation, dof, torso_pivot,
//     position, unmatched_roles, mpjpe, pa_mpjpe, lost of the representation floor, and
//     "fit": {median_ms, max_ms, total_s, median_iterations, max_iterations,
//     num_not_converged, rms_residual_max_mm, rms_residual_mm: [per frame]},
//   "timing": {num_frames, num_ok, num_reinitialised, num_failed, median_total_ms,
//     median_prepare_ms, median_sfs_ms, median_align_ms, total_s, median_lm_iterations,
//     median_final_cost},
//   "options": {lost_position_error_mm, lost_rotation_error_deg, lost_rotation_rule
//     ("representable" or "geodesic"), lost_min_frames, representation_floor,
//     floor_max_iterations}.
// docs/track_format.md ("eval.json") defines every field.
// Per-frame values that do not exist (PA-MPJPE with fewer than 3 roles) are null.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "metrics/report/metrics_json.h"
#include "metrics/track/track_evaluation.h"

namespace sfsat {

nlohmann::json TrackEvaluationToJson(const TrackEvaluation& evaluation);
// The table of `sfsat eval track`: summary, per-joint geodesic error and its split, the
// floor beside each, the lost-limb rule and lost limbs, the floor's fit time, timing.
std::vector<MetricRow> TrackEvaluationRows(const TrackEvaluation& evaluation);

}  // namespace sfsat
