// One frame of articulated alignment: Levenberg-Marquardt over the state of a
// KinematicChain minimising the forward and backward errors (Cheung et al.
// Part II §3.2), with visibility refreshed between LM runs (the outer loop of
// tracker/align/alignment_loop.h, shared with the rigid aligner).
//
// Per outer iteration: move the model points by the current state, z-buffer them
// per run-time camera (forward visibility), map the run-time CSPs back into the
// reference frame and test them against the static model's depth map in each
// reference camera (backward visibility, depth maps computed once in
// PrepareReferenceViews), then run LM with that visibility held fixed.
//
// Only the blocks in free_blocks move (hierarchical tracking: {0} for the torso,
// then the blocks of one limb); only the points of parts whose own block (the
// joint that attaches them, the torso's 6 DOF for the torso) is free contribute.
// Units: pixels for silhouette distances, RGB [0, 1] colors.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/model/articulated_model.h"
#include "core/util/status.h"
#include "tracker/align/alignment_loop.h"
#include "tracker/align/kinematic_chain.h"
#include "tracker/align/packed_camera_image.h"
#include "tracker/align/point_visibility.h"
#include "tracker/sfs/camera_frame.h"

namespace sfsat {

// A run-time colored surface point assigned to a part (the backward term's input).
struct BackwardPoint {
  Eigen::Vector3d position_in_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d color_rgb = Eigen::Vector3d::Zero();  // [0, 1]
  int part_id = 0;
};

// The model's reference views prepared once: distance transforms and smoothed
// colors of its reference images, and depth maps of its static points.
struct ReferenceViews {
  FrameObservation observation;
  std::vector<PointDepthBuffer> depth;  // one per reference camera
  // Distance and color packed for the lookups (tracker/align/packed_camera_image.h),
  // one per reference camera; may be empty (the lookups then read observation).
  std::vector<PackedCameraImage> packed;
};
StatusOr<ReferenceViews> PrepareReferenceViews(const ArticulatedModel& model,
                                               const PrepareOptions& prepare,
                                               const PointVisibilityOptions& visibility);

struct ArticulatedAlignmentOptions {
  bool use_forward = true;     // model points into the run-time frame
  bool use_backward = true;    // run-time CSPs into the reference views
  bool use_silhouette = true;  // distance-to-silhouette residuals
  bool use_color = true;       // color residuals
  // Weight of the squared silhouette distance (pixels^2) against the squared
  // color difference (RGB [0, 1]). Larger trusts outlines more than texture; the
  // silhouette term alone is ambiguous under motions that keep points inside,
  // and at 640x480 the color term pins the joint rotations down better.
  double tau = 0.005;
  // See tracker/align/alignment_costs.h.
  double boundary_offset_px = 0.5;
  // Visibility is recomputed this many times at most; each time one LM run.
  int max_outer_iterations = 3;
  // LM iterations per outer iteration. More converges further from a poor start.
  int max_lm_iterations = 50;
  // Stop the outer loop when no state entry moved more than this (rad or m).
  double outer_step_tolerance = 1e-5;
  // Stop the outer loop, before its next LM run, when the last run converged and
  // at most this fraction of the visibility flags (point, camera) changed with the
  // refresh: 0 stops only when the next run would solve exactly the same problem
  // from its optimum; larger skips refreshes that change little.
  double outer_visibility_change = 0.0;
  // LM stops when the relative cost decrease of an iteration falls below this
  // (Ceres' function_tolerance). Each stage's outer loop restarts LM after the
  // visibility refresh, so a run need not squeeze the last digits out: a larger
  // tolerance saves LM iterations (about a fifth from 1e-6 to 1e-5) at the price
  // of a less converged pose.
  double function_tolerance = 1e-5;
  PointVisibilityOptions visibility;
  // Threads that evaluate the residuals of each LM run.
  int num_threads = 1;
  AlignmentSolver solver = AlignmentSolver::kDenseLm;
  // Optional extra residuals (pose priors, tracker/align/pose_priors.h), added to
  // each LM problem: called with which blocks are free, the state the problem
  // optimises and the problem. Not part of the configuration.
  std::function<void(const std::vector<bool>& block_is_free, double* state,
                     ceres::Problem* problem)>
      add_extra_residuals;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = ArticulatedAlignmentOptions;
    v.Field("use_forward", &O::use_forward, "",
            "the forward term: model points into the run-time frame (`--no-forward`)");
    v.Field("use_backward", &O::use_backward, "",
            "the backward term: run-time CSPs into the model's reference views "
            "(`--no-backward`)");
    v.Field("use_silhouette", &O::use_silhouette, "",
            "distance-to-silhouette residuals (`--no-silhouette`)");
    v.Field("use_color", &O::use_color, "", "color residuals (`--no-color`)");
    v.Field("tau", &O::tau, "RGB²/px²",
            "weight of the squared silhouette distance against the squared color difference "
            "(RGB [0, 1]): larger trusts outlines more than texture (`--tau`)");
    v.Field("boundary_offset_px", &O::boundary_offset_px, "px",
            "the silhouette edge lies this far past the last foreground pixel centre");
    v.Field("max_outer_iterations", &O::max_outer_iterations, "",
            "visibility refreshes per stage, each followed by one LM run");
    v.Field("max_lm_iterations", &O::max_lm_iterations, "",
            "LM iterations per run: more converges further from a poor start");
    v.Field("outer_step_tolerance", &O::outer_step_tolerance, "rad or m",
            "stop refreshing when no state entry moved more than this");
    v.Field("outer_visibility_change", &O::outer_visibility_change, "",
            "stop refreshing when the last LM run converged and at most this fraction of the "
            "(point, camera) visibility flags changed: 0 only when unchanged, larger skips "
            "refreshes that change little");
    v.Field("function_tolerance", &O::function_tolerance, "",
            "LM stops when an iteration lowers the cost by less than this fraction (Ceres' "
            "function_tolerance): larger saves iterations for a less converged pose");
    v.Group("visibility", &O::visibility);
    v.Field("num_threads", &O::num_threads, "",
            "threads of each LM run's evaluations; results do not depend on it");
    v.Field("solver", &O::solver, "",
            "the LM solver: Ceres' LM iteration on a dense system that each part adds its "
            "J^T J to (`dense_lm`), or ceres::Solve with sparse or dense normal Cholesky");
  }
};

using ArticulatedAlignmentSummary = AlignmentSummary;

// Per camera of frame, the z-buffer of the model points of the parts with
// moving[part] false, placed by the state's part motions: the occluders that stay
// put while the other parts move. A refresh then splats only the moving points
// against them (ComputePointVisibility with occluders), with exactly the flags of
// one z-buffer of all the points.
std::vector<PointDepthBuffer> StillPartsDepthBuffers(
    const KinematicChain& chain, const ArticulatedModel& model, const FrameObservation& frame,
    const std::vector<double>& state, const std::vector<bool>& moving, int splat_radius_px);

// What one frame's articulated alignment reads; everything must outlive the call.
struct ArticulatedAlignmentInput {
  const KinematicChain* chain = nullptr;
  const ArticulatedModel* model = nullptr;
  const FrameObservation* frame = nullptr;  // the run-time cameras (forward term)
  // PackFrameImages(*frame), to pack a frame once for all its stages; null (or
  // one of another size) packs it in each call (the results are the same).
  const std::vector<PackedCameraImage>* frame_packed = nullptr;
  // The backward term: the model's prepared reference views (may be null when
  // use_backward is false) and the frame's CSPs segmented into parts (null: none).
  const ReferenceViews* reference = nullptr;
  const std::vector<BackwardPoint>* csps = nullptr;
};

// Aligns the model to one frame, starting from and updating *state (chain.num_dof()
// values). free_blocks: block indices that move (empty = all).
StatusOr<ArticulatedAlignmentSummary> AlignArticulated(const ArticulatedAlignmentInput& input,
                                                       const std::vector<int>& free_blocks,
                                                       const ArticulatedAlignmentOptions& options,
                                                       std::vector<double>* state);

// Hierarchical alignment (Part II §3.3, the paper's default): the torso's 6 DOF
// first, then each limb's blocks (KinematicChain::HierarchicalBlockGroups) about
// its now fixed root joint. The summary adds up iterations and time over the
// stages; initial_cost is the first stage's, final_cost the last stage's (the
// stages' residual sets differ, so costs of different stages do not compare).
StatusOr<ArticulatedAlignmentSummary> AlignHierarchical(const ArticulatedAlignmentInput& input,
                                                        const ArticulatedAlignmentOptions& options,
                                                        std::vector<double>* state);

}  // namespace sfsat
