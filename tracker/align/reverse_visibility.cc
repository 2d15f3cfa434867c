#include "tracker/align/reverse_visibility.h"

#include <optional>

#include "core/util/parallel_for.h"
#include "tracker/sfs/hull_depth_map.h"
#include "tracker/sfs/hull_visibility.h"
#include "tracker/sfs/silhouette_view.h"

namespace sfsat {

std::vector<Camera> MovedCameras(const std::vector<Camera>& cameras,
                                 const Rigid3d& world_from_points) {
  std::vector<Camera> moved = cameras;
  for (Camera& camera : moved) camera.cam_from_world = camera.cam_from_world * world_from_points;
  return moved;
}

std::vector<std::vector<uint8_t>> HullVisibilityFlags(
    const VisualHull& hull, const OccupancyBricks& bricks, const std::vector<Camera>& cameras,
    const std::vector<Eigen::Vector3d>& points_in_world, double start_offset_voxels,
    int num_threads) {
  std::vector<std::vector<uint8_t>> flags(cameras.size(),
                                          std::vector<uint8_t>(points_in_world.size(), 0));
  if (hull.num_occupied_voxels == 0) {
    // Nothing can hide a point: visible wherever it projects into the image.
    for (size_t k = 0; k < cameras.size(); ++k) {
      for (size_t i = 0; i < points_in_world.size(); ++i) {
        const std::optional<Eigen::Vector2d> uv = cameras[k].Project(points_in_world[i]);
        flags[k][i] = uv && cameras[k].InImage(*uv) ? 1 : 0;
      }
    }
    return flags;
  }
  if (hull.surface_voxels.empty()) {
    // No depth maps without surface voxels: every test marches.
    ParallelFor(static_cast<int64_t>(cameras.size()),
                NumWorkers(num_threads, static_cast<int64_t>(cameras.size())), [&](int64_t k, int) {
                  const Eigen::Vector3d centre = cameras[k].CenterInWorld();
                  for (size_t i = 0; i < points_in_world.size(); ++i) {
                    const std::optional<Eigen::Vector2d> uv =
                        cameras[k].Project(points_in_world[i]);
                    flags[k][i] = uv && cameras[k].InImage(*uv) &&
                                  VisibleThroughHull(hull.grid, points_in_world[i], centre,
                                                     start_offset_voxels);
                  }
                });
    return flags;
  }
  // One depth map per camera (each camera's own thread builds and reads it).
  const int workers = NumWorkers(num_threads, static_cast<int64_t>(cameras.size()));
  ParallelFor(static_cast<int64_t>(cameras.size()), workers, [&](int64_t k, int) {
    const Camera& camera = cameras[k];
    const std::vector<HullDepthMap> maps = BuildHullDepthMaps(hull, {camera}, 1);
    const ViewProjector projector(camera);
    const Eigen::Vector3d centre = camera.CenterInWorld();
    std::vector<uint8_t>& out = flags[k];
    for (size_t i = 0; i < points_in_world.size(); ++i) {
      const Eigen::Vector3d& p = points_in_world[i];
      Eigen::Vector2d uv;
      if (!projector.Project(p, &uv) || !camera.InImage(uv)) continue;
      const bool visible =
          projector.distorted()
              ? VisibleThroughHullWithDepthMap(hull.grid, maps[0], projector, centre, p,
                                               start_offset_voxels)
              : VisibleThroughHullWithDepthMap(hull.grid, maps[0], centre, p, projector.ToCamera(p),
                                               uv.x(), uv.y(), start_offset_voxels, &bricks);
      out[i] = visible ? 1 : 0;
    }
  });
  return flags;
}

}  // namespace sfsat
