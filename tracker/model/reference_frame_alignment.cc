#include "tracker/model/reference_frame_alignment.h"

#include <string>

namespace sfsat {

ReferenceAlignmentSummary SummarizeAlignment(const RigidAlignmentSummary& aligned,
                                             const RigidAlignmentOptions& options) {
  ReferenceAlignmentSummary summary;
  summary.initial_cost = aligned.initial_cost;
  summary.final_cost = aligned.final_cost;
  summary.num_outer_iterations = aligned.num_outer_iterations;
  summary.num_lm_iterations = aligned.num_lm_iterations;
  const int terms = (options.use_silhouette ? 1 : 0) + (options.use_color ? 1 : 0);
  summary.num_forward_visible = terms > 0 ? aligned.num_forward_residual_blocks / terms : 0;
  summary.num_backward_visible = terms > 0 ? aligned.num_backward_residual_blocks / terms : 0;
  const int residual_terms =
      aligned.num_forward_residual_blocks + aligned.num_backward_residual_blocks;
  summary.cost_per_term = residual_terms > 0 ? summary.final_cost / residual_terms : 0.0;
  summary.converged = aligned.lm_converged;
  summary.time_s = aligned.solve_time_s;
  return summary;
}

StatusOr<ReferenceAlignmentSummary> AlignToReferenceFrame(const RigidFrame& reference,
                                                          const RigidFrame& frame,
                                                          const RigidAlignmentOptions& options,
                                                          Rigid3d* frame_from_reference) {
  const std::string where = "frame " + std::to_string(frame.frame) + " to reference frame " +
                            std::to_string(reference.frame);
  if (frame.sfs.observation.cameras.size() != reference.sfs.observation.cameras.size()) {
    return Status::Error(where + ": " + std::to_string(frame.sfs.observation.cameras.size()) +
                         " cameras against " +
                         std::to_string(reference.sfs.observation.cameras.size()));
  }
  StatusOr<RigidAlignmentSummary> aligned =
      AlignRigid(reference.AlignmentFrame(), frame.AlignmentFrame(), options, frame_from_reference);
  if (!aligned.ok()) return aligned.status().WithContext(where);
  return SummarizeAlignment(*aligned, options);
}

}  // namespace sfsat
