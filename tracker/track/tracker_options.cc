// TrackerOptions: the range checks. Messages name the field by its dotted key
// relative to the struct checked ("remedy.attempts: expected >= 1").
#include "tracker/track/tracker_options.h"

namespace sfsat {

Status ModelPreparationOptions::Check() const {
  if (!(point_spacing_m >= 0 && point_spacing_m <= 0.2)) {
    return Status::Error("point_spacing_m: expected a spacing in [0, 0.2] metres");
  }
  if (!(joint_clearance_m >= 0 && joint_clearance_m <= 0.2)) {
    return Status::Error("joint_clearance_m: expected a distance in [0, 0.2] metres");
  }
  return Status::Ok();
}

Status InitialisationOptions::Check() const {
  if (torso_search_yaw_steps < 1) return Status::Error("torso_search_yaw_steps: expected >= 1");
  if (torso_hypotheses < 1) return Status::Error("torso_hypotheses: expected >= 1");
  if (state_source != "" && state_source != "file" && state_source != "oracle") {
    return Status::Error("state_source: expected file, oracle or empty, got '" + state_source +
                         "'");
  }
  return Status::Ok();
}

Status BackwardTermOptions::Check() const {
  if (max_csps < 0) return Status::Error("max_csps: expected >= 0");
  if (max_edges < 0) return Status::Error("max_edges: expected >= 0");
  return segmentation.Check().WithKeyPrefix("segmentation");
}

Status HierarchyOptions::Check() const {
  if (!(limb_outer_visibility_change <= 1.0)) {
    return Status::Error(
        "limb_outer_visibility_change: expected a fraction <= 1 (negative: alignment's)");
  }
  return Status::Ok();
}

Status RefinementOptions::Check() const {
  if (max_outer_iterations < 0) return Status::Error("max_outer_iterations: expected >= 0");
  if (max_lm_iterations < 0) return Status::Error("max_lm_iterations: expected >= 0");
  return Status::Ok();
}

Status RemedyOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(collisions.Check().WithKeyPrefix("collisions"));
  if (attempts < 1) return Status::Error("attempts: expected >= 1");
  if (!(perturbation_rad >= 0 && perturbation_rad <= 1.0)) {
    return Status::Error("perturbation_rad: expected [0, 1] radians");
  }
  return Status::Ok();
}

Status ParallelismOptions::Check() const {
  if (num_threads < 1) return Status::Error("num_threads: expected >= 1");
  return Status::Ok();
}

Status TrackerOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(model.Check().WithKeyPrefix("model"));
  SFSAT_RETURN_IF_ERROR(initialisation.Check().WithKeyPrefix("initialisation"));
  SFSAT_RETURN_IF_ERROR(sfs.Check().WithKeyPrefix("sfs"));
  SFSAT_RETURN_IF_ERROR(backward.Check().WithKeyPrefix("backward"));
  SFSAT_RETURN_IF_ERROR(alignment.Check().WithKeyPrefix("alignment"));
  SFSAT_RETURN_IF_ERROR(hierarchy.Check().WithKeyPrefix("hierarchy"));
  SFSAT_RETURN_IF_ERROR(refinement.Check().WithKeyPrefix("refinement"));
  SFSAT_RETURN_IF_ERROR(twist_search.Check().WithKeyPrefix("twist_search"));
  SFSAT_RETURN_IF_ERROR(remedy.Check().WithKeyPrefix("remedy"));
  SFSAT_RETURN_IF_ERROR(priors.Check().WithKeyPrefix("priors"));
  return parallelism.Check().WithKeyPrefix("parallelism");
}

}  // namespace sfsat
