// The state of an articulated model that reproduces a sequence's ground truth, for
// the harness: `sfsat track --init oracle` (an ablation that starts tracking from
// the truth) and the collision test at the true poses (`sfsat eval collisions`).
// The tracker itself never reads gt/; these values are computed outside it and
// passed in.
//
// The true part motions in the model's terms are M_p(t) = D_p(t) * D_p(ref)^-1
// (metrics/track/track_evaluation.h): D_p the ground truth's motion of part p
// from the avatar's rest pose, ref the model's reference frame. The state (the
// DOF layout of core/model/articulated_model.h) is their projection onto the
// DOF (ProjectMotionsOntoState, metrics/track/representation_floor.h), per block:
//  - torso: the angle-axis of R(M_torso) and the pivot's translation M(c) - c;
//  - ball joint: the angle-axis of Q = R(M_parent)^-1 * R(M_child);
//  - hinge: the twist of Q about the joint's hinge axis (core/geometry/swing_twist.h),
//    the part of Q a hinge can represent.
// A model whose joints are exact for the motion (the oracle model of the same
// avatar) then poses every part exactly.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/ground_truth/ground_truth.h"
#include "core/model/articulated_model.h"
#include "core/util/status.h"

namespace sfsat {

// What turns the ground truth into the model's part motions: per part the inverse
// of its reference motion D_p(ref), and for a trunk segment (body_model.h) the
// motion of its role's skeleton joint in every gt frame (empty for the 9 body
// parts, which the gt tables hold).
struct TruePartMotionSource {
  std::vector<Rigid3d> reference_inverse;
  std::vector<std::vector<Rigid3d>> segment_motions;

  // M_p of part p (index into `parts`, the list it was resolved for) at a gt frame
  // (in range: the caller checks).
  Rigid3d Motion(const GroundTruth& gt, const std::vector<ModelPart>& parts, int p,
                 int frame) const;
};

// Resolves `parts` against the ground truth and D_p(ref) by part id
// (reference_motions). Errors name the part as "<label> '<name>'" ("track part",
// "model part"): a part that is neither a body part nor a trunk segment, a segment
// whose role the skeleton lacks, or a part without a reference motion.
StatusOr<TruePartMotionSource> ResolveTruePartMotions(
    const std::vector<ModelPart>& parts, const GroundTruth& gt,
    const std::vector<std::pair<int, Rigid3d>>& reference_motions, const std::string& label);

// M_p per model part (model order) at each of the ground-truth frames;
// reference_motions are D_p(ref) by part id (ReferencePartMotions of
// track_evaluation.h). Fails naming a frame the ground truth lacks, or a part that
// is neither a body part nor a trunk segment, or has no reference motion.
StatusOr<std::vector<std::vector<Rigid3d>>> TruePartMotionsOfFrames(
    const ArticulatedModel& model, const GroundTruth& gt, const std::vector<int>& frames,
    const std::vector<std::pair<int, Rigid3d>>& reference_motions);

// The true state at each of `frames` of sequence_dir (its gt/). D_p(ref) come from
// the model's provenance.reference_part_motions (oracle models), else from the gt/
// of its provenance.sequence at provenance.frame (models built from images), or of
// reference_sequence when given. Errors name the sequence, the frame or the field.
StatusOr<std::vector<std::vector<double>>> TrueModelStates(const ArticulatedModel& model,
                                                           const std::string& sequence_dir,
                                                           const std::vector<int>& frames,
                                                           const std::string& reference_sequence);

}  // namespace sfsat
