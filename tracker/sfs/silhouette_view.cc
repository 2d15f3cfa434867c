#include "tracker/sfs/silhouette_view.h"

namespace sfsat {

std::vector<SilhouetteView> SilhouetteViews(const FrameObservation& frame) {
  std::vector<SilhouetteView> views;
  views.reserve(frame.cameras.size());
  for (const PreparedCamera& c : frame.cameras) views.push_back({c.camera, c.mask});
  return views;
}

ViewProjector::ViewProjector(const Camera& camera)
    : intrinsics_(camera.intrinsics),
      rotation_(camera.cam_from_world.RotationMatrix()),
      translation_(camera.cam_from_world.translation),
      fx_(camera.intrinsics.fx),
      fy_(camera.intrinsics.fy),
      cx_(camera.intrinsics.cx),
      cy_(camera.intrinsics.cy),
      distorted_(camera.intrinsics.HasDistortion()) {}

bool InsideView(const SilhouetteView& view, const ViewProjector& projector,
                const Eigen::Vector3d& p_in_world, OutsideImagePolicy outside) {
  Eigen::Vector2d uv;
  if (!projector.Project(p_in_world, &uv)) return false;
  const int c = PixelIndex(uv.x()), r = PixelIndex(uv.y());
  if (c < 0 || r < 0 || c >= view.mask.cols || r >= view.mask.rows) {
    return outside == OutsideImagePolicy::kUnconstrained;
  }
  return view.mask.at<uint8_t>(r, c) != 0;
}

}  // namespace sfsat
