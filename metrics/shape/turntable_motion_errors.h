// Errors of recovered turntable motions against the truth (DESIGN.md §7,
// modeling: turntable motion error per frame). Both are motions from the
// reference frame: frame_from_reference = M_j (estimate) and the true
// G_j = D_j D_ref^-1 (gt/part_motions.csv, D the torso's motion from the
// subject's reference pose; on a turntable every part shares it).
//  - rotation error: the geodesic angle |log(R_est^T R_true)| (degrees);
//  - translation error: |M_j c - G_j c| (mm) at a point c of the subject (the
//    centroid of its true surface at the reference frame), so a rotation error
//    about the world origin, metres from the subject, does not read as a
//    translation error.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"

namespace sfsat {

struct FrameMotionError {
  int frame = 0;
  double rotation_error_deg = 0;
  double translation_error_mm = 0;
};

struct MotionErrors {
  std::vector<FrameMotionError> frames;  // the reference frame included (zero error)
  double rotation_rms_deg = 0;
  double rotation_max_deg = 0;
  double translation_rms_mm = 0;
  double translation_max_mm = 0;
};

// estimated[i] and truth[i] are the motions of frames[i]; RMS and max over all
// frames (the reference frame counts, with its error of zero by construction).
StatusOr<MotionErrors> ComputeMotionErrors(const std::vector<int>& frames,
                                           const std::vector<Rigid3d>& estimated,
                                           const std::vector<Rigid3d>& truth,
                                           const Eigen::Vector3d& centre_m);

}  // namespace sfsat
