#include "metrics/shape/turntable_motion_errors.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/rotation.h"

namespace sfsat {

StatusOr<MotionErrors> ComputeMotionErrors(const std::vector<int>& frames,
                                           const std::vector<Rigid3d>& estimated,
                                           const std::vector<Rigid3d>& truth,
                                           const Eigen::Vector3d& centre_m) {
  if (frames.empty() || estimated.size() != frames.size() || truth.size() != frames.size()) {
    return Status::Error(
        "ComputeMotionErrors: expected one estimate and one truth per frame, got " +
        std::to_string(frames.size()) + " frames, " + std::to_string(estimated.size()) +
        " estimates, " + std::to_string(truth.size()) + " truths");
  }
  MotionErrors errors;
  double rotation_sq = 0, translation_sq = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    FrameMotionError e;
    e.frame = frames[i];
    e.rotation_error_deg = RadToDeg(GeodesicAngleRad(estimated[i].rotation, truth[i].rotation));
    e.translation_error_mm = (estimated[i] * centre_m - truth[i] * centre_m).norm() * 1e3;
    rotation_sq += e.rotation_error_deg * e.rotation_error_deg;
    translation_sq += e.translation_error_mm * e.translation_error_mm;
    errors.rotation_max_deg = std::max(errors.rotation_max_deg, e.rotation_error_deg);
    errors.translation_max_mm = std::max(errors.translation_max_mm, e.translation_error_mm);
    errors.frames.push_back(e);
  }
  const double n = static_cast<double>(frames.size());
  errors.rotation_rms_deg = std::sqrt(rotation_sq / n);
  errors.translation_rms_mm = std::sqrt(translation_sq / n);
  return errors;
}

}  // namespace sfsat
