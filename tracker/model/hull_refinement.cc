#include "tracker/model/hull_refinement.h"

#include <string>

namespace sfsat {

StatusOr<std::vector<SilhouetteView>> RefinementViews(
    const CameraRig& rig, const std::vector<std::vector<cv::Mat>>& masks,
    const std::vector<Rigid3d>& frame_from_reference) {
  if (masks.size() != frame_from_reference.size()) {
    return Status::Error("RefinementViews: " + std::to_string(masks.size()) +
                         " frames of masks but " + std::to_string(frame_from_reference.size()) +
                         " motions");
  }
  std::vector<SilhouetteView> views;
  views.reserve(masks.size() * rig.cameras.size());
  for (size_t j = 0; j < masks.size(); ++j) {
    if (masks[j].size() != rig.cameras.size()) {
      return Status::Error("RefinementViews: frame " + std::to_string(j) + " has " +
                           std::to_string(masks[j].size()) + " masks, the rig " +
                           std::to_string(rig.size()) + " cameras");
    }
    for (size_t k = 0; k < rig.cameras.size(); ++k) {
      SilhouetteView view;
      view.camera = rig.cameras[k];
      view.camera.cam_from_world = rig.cameras[k].cam_from_world * frame_from_reference[j];
      view.mask = masks[j][k];
      views.push_back(std::move(view));
    }
  }
  SFSAT_RETURN_IF_ERROR(ValidateSilhouetteViews(views).WithContext("RefinementViews"));
  return views;
}

StatusOr<VisualHull> RefineVisualHull(const CameraRig& rig,
                                      const std::vector<std::vector<cv::Mat>>& masks,
                                      const std::vector<Rigid3d>& frame_from_reference,
                                      const VisualHullOptions& options) {
  SFSAT_ASSIGN_OR_RETURN(const std::vector<SilhouetteView> views,
                         RefinementViews(rig, masks, frame_from_reference));
  return CarveVisualHull(views, options);
}

}  // namespace sfsat
