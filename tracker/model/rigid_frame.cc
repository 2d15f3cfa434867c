#include "tracker/model/rigid_frame.h"

#include <algorithm>
#include <string>

namespace sfsat {

Status RigidFrameOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(sfs.Check().WithContext("sfs"));
  if (!sfs.compute_edges || !sfs.compute_csps) {
    return Status::Error("sfs.compute_edges, sfs.compute_csps: rigid alignment needs the CSPs");
  }
  if (!sfs.prepare.prepare_color || !sfs.prepare.prepare_distance) {
    return Status::Error(
        "sfs.prepare.prepare_color, sfs.prepare.prepare_distance: the alignment costs need both");
  }
  if (max_points < 0) return Status::Error("max_points: expected >= 0 (0 keeps all)");
  if (min_points < 1) return Status::Error("min_points: expected >= 1");
  if (max_points > 0 && max_points < min_points) {
    return Status::Error("max_points: expected >= min_points (" + std::to_string(min_points) + ")");
  }
  return Status::Ok();
}

namespace {

Eigen::Vector3d OccupiedCentroid(const VoxelGrid& grid) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int64_t count = 0;
  for (int z = 0; z < grid.dims.z(); ++z) {
    for (int y = 0; y < grid.dims.y(); ++y) {
      for (int x = 0; x < grid.dims.x(); ++x) {
        if (grid.occupancy[grid.Index(x, y, z)] == 0) continue;
        sum += Eigen::Vector3d(x, y, z);
        ++count;
      }
    }
  }
  return grid.Center(0, 0, 0) + grid.voxel_size_m * sum / static_cast<double>(count);
}

}  // namespace

StatusOr<RigidFrame> PrepareRigidFrame(int frame, const CameraRig& rig,
                                       const std::vector<cv::Mat>& images_bgr,
                                       const std::vector<cv::Mat>& masks,
                                       const RigidFrameOptions& options,
                                       std::vector<PackedCameraImage>* reuse) {
  const std::string where = "frame " + std::to_string(frame);
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("rigid frame options"));
  if (images_bgr.size() != rig.cameras.size() || masks.size() != rig.cameras.size()) {
    return Status::Error(where + ": expected " + std::to_string(rig.size()) +
                         " images and masks (one per camera), got " +
                         std::to_string(images_bgr.size()) + " and " +
                         std::to_string(masks.size()));
  }
  RigidFrame out;
  out.frame = frame;
  StatusOr<HullResult> sfs = ComputeFrameHull(rig, images_bgr, masks, options.sfs);
  if (!sfs.ok()) return sfs.status().WithContext(where);
  out.sfs = std::move(*sfs);
  if (out.sfs.hull.num_occupied_voxels == 0) {
    return Status::Error(where + ": the visual hull is empty (the silhouette cones do not meet)");
  }
  out.num_csps_found = static_cast<int>(out.sfs.csps.points.size());
  if (out.num_csps_found < options.min_points) {
    return Status::Error(where + ": " + std::to_string(out.num_csps_found) +
                         " colored surface points, at least " + std::to_string(options.min_points) +
                         " needed (is the subject textured and seen by the cameras?)");
  }
  out.sfs.edges.edges.clear();
  out.sfs.edges.edges.shrink_to_fit();
  if (reuse != nullptr) out.packed = std::move(*reuse);
  RepackFrameImages(out.sfs.observation, kPackedWindowMarginPx, &out.packed);
  out.bricks = PackOccupancy(out.sfs.hull.grid, options.sfs.hull.num_threads);
  out.hull_centroid_m = OccupiedCentroid(out.sfs.hull.grid);

  const std::vector<ColoredSurfacePoint>& found = out.sfs.csps.points;
  const size_t wanted =
      options.max_points > 0 ? std::min<size_t>(found.size(), options.max_points) : found.size();
  const double step = static_cast<double>(found.size()) / static_cast<double>(wanted);
  out.points.reserve(wanted);
  for (size_t i = 0; i < wanted; ++i) {
    ColoredSurfacePoint point = found[static_cast<size_t>(i * step)];
    point.color_rgb = point.color_rgb.cwiseMax(0.0f).cwiseMin(1.0f);
    out.points.push_back(point);
  }
  return out;
}

RigidAlignmentFrame RigidFrame::AlignmentFrame() const {
  RigidAlignmentFrame frame;
  frame.observation = &sfs.observation;
  frame.packed = &packed;
  frame.hull = &sfs.hull;
  frame.bricks = &bricks;
  frame.csps = &points;
  return frame;
}

}  // namespace sfsat
