#include "tracker/track/point_visibility.h"

#include <cmath>
#include <limits>

namespace sfsat {
namespace {

// Depth and pixel of a world point; false when behind the camera or outside.
bool DepthAndPixel(const Camera& camera, const Eigen::Vector3d& p_in_world, double* depth_m,
                   int* col, int* row) {
  const Eigen::Vector3d p = camera.cam_from_world * p_in_world;
  double uv[2];
  if (!ProjectPointInCamera(camera.intrinsics, p.data(), uv)) return false;
  *col = static_cast<int>(std::floor(uv[0] + 0.5));
  *row = static_cast<int>(std::floor(uv[1] + 0.5));
  if (*col < 0 || *row < 0 || *col >= camera.intrinsics.width || *row >= camera.intrinsics.height) {
    return false;
  }
  *depth_m = p.z();
  return true;
}

}  // namespace

Status PointVisibilityOptions::Check() const {
  if (splat_radius_px < 0 || splat_radius_px > 50) {
    return Status::Error("splat_radius_px: expected an integer in [0, 50], got " +
                         std::to_string(splat_radius_px));
  }
  if (!(depth_tolerance_m > 0.0) || !std::isfinite(depth_tolerance_m)) {
    return Status::Error("depth_tolerance_m: expected a positive number");
  }
  return Status::Ok();
}

PointDepthBuffer::PointDepthBuffer(const Camera& camera,
                                   const std::vector<Eigen::Vector3d>& points_in_world,
                                   int splat_radius_px)
    : camera_(camera),
      depth_m_(camera.intrinsics.height, camera.intrinsics.width, CV_32FC1,
               cv::Scalar(std::numeric_limits<float>::infinity())) {
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  for (const Eigen::Vector3d& p : points_in_world) {
    double depth = 0;
    int col = 0, row = 0;
    if (!DepthAndPixel(camera, p, &depth, &col, &row)) continue;
    const float d = static_cast<float>(depth);
    for (int y = std::max(0, row - splat_radius_px); y <= std::min(h - 1, row + splat_radius_px);
         ++y) {
      float* line = depth_m_.ptr<float>(y);
      for (int x = std::max(0, col - splat_radius_px); x <= std::min(w - 1, col + splat_radius_px);
           ++x) {
        if (d < line[x]) line[x] = d;
      }
    }
  }
}

bool PointDepthBuffer::IsVisible(const Eigen::Vector3d& p_in_world,
                                 double depth_tolerance_m) const {
  double depth = 0;
  int col = 0, row = 0;
  if (!DepthAndPixel(camera_, p_in_world, &depth, &col, &row)) return false;
  return depth <= depth_m_.at<float>(row, col) + depth_tolerance_m;
}

std::vector<uint8_t> ComputePointVisibility(const Camera& camera,
                                            const std::vector<Eigen::Vector3d>& points_in_world,
                                            const PointVisibilityOptions& options) {
  const PointDepthBuffer buffer(camera, points_in_world, options.splat_radius_px);
  std::vector<uint8_t> visible(points_in_world.size(), 0);
  for (size_t i = 0; i < points_in_world.size(); ++i) {
    visible[i] = buffer.IsVisible(points_in_world[i], options.depth_tolerance_m) ? 1 : 0;
  }
  return visible;
}

}  // namespace sfsat
