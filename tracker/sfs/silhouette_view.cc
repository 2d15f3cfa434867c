#include "tracker/sfs/silhouette_view.h"

#include <algorithm>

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

int SilhouetteBorderSides(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  if (mask.empty()) return 0;
  int sides = 0;
  const int last_col = mask.cols - 1, last_row = mask.rows - 1;
  for (int r = 0; r < mask.rows; ++r) {
    const uint8_t* row = mask.ptr<uint8_t>(r);
    if (row[0]) sides |= kLeftSide;
    if (row[last_col]) sides |= kRightSide;
  }
  const uint8_t* top = mask.ptr<uint8_t>(0);
  const uint8_t* bottom = mask.ptr<uint8_t>(last_row);
  for (int c = 0; c < mask.cols; ++c) {
    if (top[c]) sides |= kTopSide;
    if (bottom[c]) sides |= kBottomSide;
  }
  return sides;
}

bool InsideView(const SilhouetteView& view, const ViewProjector& projector,
                const Eigen::Vector3d& p_in_world, OutsideImagePolicy outside, int border_sides) {
  Eigen::Vector2d uv;
  if (!projector.Project(p_in_world, &uv)) return false;
  // Clamp before converting: far off-axis points can exceed the int range.
  const int c = PixelIndex(std::clamp(uv.x(), -1e8, 1e8));
  const int r = PixelIndex(std::clamp(uv.y(), -1e8, 1e8));
  if (c < 0 || r < 0 || c >= view.mask.cols || r >= view.mask.rows) {
    return outside == OutsideImagePolicy::kUnconstrained &&
           OutsidePixelIsFree(c, r, view.mask.cols, view.mask.rows, border_sides);
  }
  return view.mask.at<uint8_t>(r, c) != 0;
}

bool InsideView(const SilhouetteView& view, const ViewProjector& projector,
                const Eigen::Vector3d& p_in_world, OutsideImagePolicy outside) {
  const int sides = outside == OutsideImagePolicy::kUnconstrained && view.mask.type() == CV_8UC1
                        ? SilhouetteBorderSides(view.mask)
                        : 0;
  return InsideView(view, projector, p_in_world, outside, sides);
}

}  // namespace sfsat
