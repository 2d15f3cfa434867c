// The coarse search that starts the first alignment of a turntable sequence
// (docs/algorithms.md §3 [choice]): the turntable's speed is unknown, so the motion
// from the reference frame to the next is not near the identity. Candidates
// turn the reference frame about the vertical axis (world +Z) through its hull
// centroid by evenly spaced yaws and carry that centroid onto the frame's hull
// centroid; each gets a short rigid alignment (reference_frame_alignment.h).
// The best few, with distinct refined yaws, are then aligned in full, and the
// one with the lowest cost per residual term wins: a periodic texture gives
// the color term minima a texture period apart, which a short run cannot
// rank.
//
// The ranking also says how well the yaw is determined: `ambiguity_ratio` is
// the lowest cost per term (after the full alignment where there was one)
// among the candidates whose yaw lies more than distinct_yaw_deg from the
// winner's, over the winner's. Near 1, two
// different yaws explain the images about equally well (an untextured subject
// whose silhouettes repeat).
#pragma once

#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"
#include "tracker/model/reference_frame_alignment.h"
#include "tracker/model/rigid_frame.h"

namespace sfsat {

struct CoarseYawSearchOptions {
  // Off: the first alignment starts from the identity (or from the given start).
  bool enabled = true;
  // Candidate yaws over 360 degrees. The alignment's basin is a few tens of
  // degrees wide, so 12 candidates (30 degrees apart) leave none unreached;
  // more cost linearly.
  int num_yaw_steps = 12;
  // LM iterations of each candidate's short alignment (one visibility pass).
  int max_lm_iterations = 8;
  // Candidates (the lowest short-run costs with distinct refined yaws) aligned
  // in full before the winner is chosen.
  int num_full_alignments = 3;
  // Candidates whose refined yaws differ by more than this count as distinct
  // minima for ambiguity_ratio.
  double distinct_yaw_deg = 30.0;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = CoarseYawSearchOptions;
    v.Field("enabled", &O::enabled, "",
            "search the first step's yaw; off starts it from the identity (`--no-coarse-search`)");
    v.Field("num_yaw_steps", &O::num_yaw_steps, "", "candidate yaws over 360 degrees");
    v.Field("max_lm_iterations", &O::max_lm_iterations, "",
            "LM iterations of each candidate's short alignment");
    v.Field("num_full_alignments", &O::num_full_alignments, "",
            "the best candidates with distinct yaws aligned in full");
    v.Field("distinct_yaw_deg", &O::distinct_yaw_deg, "deg",
            "refined yaws further apart than this are distinct minima");
  }
};

struct CoarseYawCandidate {
  double start_yaw_deg = 0;    // the candidate's yaw
  double refined_yaw_deg = 0;  // yaw of the rotation after its short alignment
  double cost_per_term = 0;
  // After the full alignment, for the candidates that had one.
  bool fully_aligned = false;
  double final_yaw_deg = 0;
  double final_cost_per_term = 0;
};

struct CoarseYawSearchResult {
  Rigid3d frame_from_reference;  // the winner, after its full alignment
  std::vector<CoarseYawCandidate> candidates;
  int best = -1;  // index into candidates (one that was fully aligned)
  // >= 1; see the header comment (infinity when every candidate found the same yaw).
  double ambiguity_ratio = 0;
  double time_s = 0;
};

StatusOr<CoarseYawSearchResult> SearchYaw(const RigidFrame& reference, const RigidFrame& frame,
                                          const RigidAlignmentOptions& alignment,
                                          const CoarseYawSearchOptions& options);

// The rotation angle about world +Z of a rotation's yaw (the angle of its image
// of world +X in the XY plane), degrees in (-180, 180].
double YawDeg(const Eigen::Quaterniond& rotation);

}  // namespace sfsat
