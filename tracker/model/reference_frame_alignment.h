// Rigid alignment of one frame to a reference frame (Cheung et al. Part II
// §2.3, Part I §4; docs/algorithms.md §3): the 6-DOF motion M = frame_from_reference
// that carries the reference frame's CSPs into the frame's silhouettes and
// colors (forward term) and the frame's CSPs, mapped back by M^-1, into the
// reference frame's (backward term). This is AlignRigid
// (tracker/align/rigid_alignment.h) on two prepared frames: the tracker's
// residuals, sampler and dense LM on a one-part chain, with the paper's reverse
// approach for visibility; this file adds the frame bookkeeping and the figures
// the turntable stage ranks and reports by.
//
// Units: pixels for silhouette distances, RGB [0, 1] colors; the cost is
// 1/2 sum of squared residuals, tau weighting the squared silhouette distance
// against the squared color difference.
#pragma once

#include "core/geometry/rigid3.h"
#include "core/util/status.h"
#include "tracker/align/rigid_alignment.h"
#include "tracker/model/rigid_frame.h"

namespace sfsat {

struct ReferenceAlignmentSummary {
  double initial_cost = 0;  // of the first LM run
  double final_cost = 0;    // of the last LM run
  int num_outer_iterations = 0;
  int num_lm_iterations = 0;
  // Visible (point, camera) pairs of the last outer iteration, per term.
  int num_forward_visible = 0;
  int num_backward_visible = 0;
  // final_cost over the number of residual terms: comparable between runs
  // whose visibility differs (the coarse search ranks candidates by it).
  double cost_per_term = 0;
  bool converged = false;
  double time_s = 0;
};

// The figures of one AlignRigid run as the stage reports them.
ReferenceAlignmentSummary SummarizeAlignment(const RigidAlignmentSummary& aligned,
                                             const RigidAlignmentOptions& options);

// Aligns `frame` to `reference`, starting from and updating
// *frame_from_reference (maps reference world points to frame world points).
// Errors name both frames.
StatusOr<ReferenceAlignmentSummary> AlignToReferenceFrame(const RigidFrame& reference,
                                                          const RigidFrame& frame,
                                                          const RigidAlignmentOptions& options,
                                                          Rigid3d* frame_from_reference);

}  // namespace sfsat
