#include "tracker/model/shape_surface.h"

#include <algorithm>
#include <chrono>

#include "core/util/parallel_for.h"
#include "tracker/sfs/hull_visibility.h"
#include "tracker/sfs/occupancy_bricks.h"
#include "tracker/sfs/silhouette_view.h"

namespace sfsat {
namespace {

// Bilinear RGB [0, 1] of a CV_8UC3 BGR image at pixel (u, v), clamped to the border.
Eigen::Vector3f BilinearRgb8(const cv::Mat& bgr, double u, double v) {
  const int w = bgr.cols, h = bgr.rows;
  u = std::clamp(u, 0.0, static_cast<double>(w - 1));
  v = std::clamp(v, 0.0, static_cast<double>(h - 1));
  const int c0 = std::min(static_cast<int>(u), w - 1), r0 = std::min(static_cast<int>(v), h - 1);
  const int c1 = std::min(c0 + 1, w - 1), r1 = std::min(r0 + 1, h - 1);
  const float a = static_cast<float>(u - c0), b = static_cast<float>(v - r0);
  const auto at = [&](int r, int c) {
    const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
    return Eigen::Vector3f(p[2], p[1], p[0]);
  };
  const Eigen::Vector3f top = at(r0, c0) * (1 - a) + at(r0, c1) * a;
  const Eigen::Vector3f bottom = at(r1, c0) * (1 - a) + at(r1, c1) * a;
  return (top * (1 - b) + bottom * b) / 255.0f;
}

}  // namespace

Status ShapeSurfaceOptions::Check() const {
  if (normal_radius_voxels < 1 || normal_radius_voxels > 8) {
    return Status::Error("normal_radius_voxels: expected an integer in [1, 8]");
  }
  if (num_best_views < 1) return Status::Error("num_best_views: expected >= 1");
  if (!(min_facing_cosine >= -1.0 && min_facing_cosine < 1.0)) {
    return Status::Error("min_facing_cosine: expected a number in [-1, 1)");
  }
  if (!(visibility_start_offset_voxels >= 0.0)) {
    return Status::Error("visibility_start_offset_voxels: expected >= 0");
  }
  return Status::Ok();
}

Eigen::Vector3d SurfaceVoxelNormal(const VoxelGrid& grid, const Eigen::Vector3i& voxel,
                                   int radius_voxels) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const int r = radius_voxels;
  for (int dz = -r; dz <= r; ++dz) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy + dz * dz > r * r) continue;
        if (grid.Occupied(voxel.x() + dx, voxel.y() + dy, voxel.z() + dz)) {
          sum -= Eigen::Vector3d(dx, dy, dz);
        }
      }
    }
  }
  const double norm = sum.norm();
  return norm > 0 ? Eigen::Vector3d(sum / norm) : Eigen::Vector3d::Zero();
}

StatusOr<ShapeSurface> ComputeShapeSurface(const VisualHull& hull,
                                           const std::vector<ColorView>& views,
                                           const ShapeSurfaceOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("shape surface options"));
  for (size_t v = 0; v < views.size(); ++v) {
    const ColorView& view = views[v];
    const cv::Size size(view.camera.intrinsics.width, view.camera.intrinsics.height);
    if (view.image_bgr.type() != CV_8UC3 || view.image_bgr.size() != size ||
        view.mask.type() != CV_8UC1 || view.mask.size() != size) {
      return Status::Error("ComputeShapeSurface: view " + std::to_string(v) + " (" +
                           view.camera.name + "): expected a CV_8UC3 image and a CV_8UC1 mask of " +
                           std::to_string(size.width) + "x" + std::to_string(size.height));
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const size_t n = hull.surface_voxels.size();
  ShapeSurface surface;
  surface.positions_m.resize(n);
  surface.normals.resize(n);
  surface.colors_rgb.assign(n, Eigen::Vector3f::Constant(0.5f));
  surface.num_views.assign(n, 0);
  const VoxelGrid& grid = hull.grid;
  const OccupancyBricks bricks = PackOccupancy(grid, options.num_threads);
  std::vector<ViewProjector> projectors;
  std::vector<Eigen::Vector3d> centres;
  for (const ColorView& view : views) {
    projectors.emplace_back(view.camera);
    centres.push_back(view.camera.CenterInWorld());
  }
  const double offset = options.visibility_start_offset_voxels * grid.voxel_size_m;
  constexpr int64_t kChunk = 256;
  const int64_t num_chunks = (static_cast<int64_t>(n) + kChunk - 1) / kChunk;
  ParallelFor(num_chunks, NumWorkers(options.num_threads, num_chunks), [&](int64_t chunk, int) {
    struct Candidate {
      double cosine;
      int view;
      Eigen::Vector2d uv;
    };
    std::vector<Candidate> candidates;
    const size_t end = std::min(n, static_cast<size_t>((chunk + 1) * kChunk));
    for (size_t i = static_cast<size_t>(chunk * kChunk); i < end; ++i) {
      const Eigen::Vector3d p = grid.Center(hull.surface_voxels[i]);
      const Eigen::Vector3d normal =
          SurfaceVoxelNormal(grid, hull.surface_voxels[i], options.normal_radius_voxels);
      surface.positions_m[i] = p;
      surface.normals[i] = normal;
      candidates.clear();
      for (size_t v = 0; v < views.size(); ++v) {
        const Eigen::Vector3d to_camera = (centres[v] - p).normalized();
        const double cosine = normal.dot(to_camera);
        if (cosine < options.min_facing_cosine) continue;
        Eigen::Vector2d uv;
        if (!projectors[v].Project(p, &uv) || !views[v].camera.InImage(uv)) continue;
        const int col = PixelIndex(uv.x()), row = PixelIndex(uv.y());
        if (views[v].mask.at<uint8_t>(row, col) == 0) continue;
        candidates.push_back({cosine, static_cast<int>(v), uv});
      }
      std::sort(candidates.begin(), candidates.end(),
                [](const Candidate& a, const Candidate& b) { return a.cosine > b.cosine; });
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      float weight = 0;
      int used = 0;
      for (const Candidate& c : candidates) {
        if (used == options.num_best_views) break;
        const Eigen::Vector3d to_camera = centres[c.view] - p;
        const double distance = to_camera.norm();
        if (distance > offset) {
          const Eigen::Vector3d from = p + to_camera * (offset / distance);
          if (SegmentHitsOccupiedVoxel(grid, bricks, from, centres[c.view])) continue;
        }
        sum += static_cast<float>(c.cosine) *
               BilinearRgb8(views[c.view].image_bgr, c.uv.x(), c.uv.y());
        weight += static_cast<float>(c.cosine);
        ++used;
      }
      if (used > 0) surface.colors_rgb[i] = sum / weight;
      surface.num_views[i] = used;
    }
  });
  surface.num_unseen =
      static_cast<int>(std::count(surface.num_views.begin(), surface.num_views.end(), 0));
  surface.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return surface;
}

}  // namespace sfsat
