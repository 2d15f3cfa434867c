#include "tracker/sfs/colored_surface_points.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "tracker/sfs/hull_visibility.h"
#include "tracker/sfs/parallel_for.h"

namespace sfsat {
namespace {

using Clock = std::chrono::steady_clock;

enum class EdgeOutcome { kCsp, kTooFewViews, kHighVariance, kNotDistinctive };

struct EdgeScratch {
  std::vector<double> variances;
  std::vector<uint8_t> visible;  // [visibility point][view]
  int64_t visibility_tests = 0;
  int samples = 0;
};

// Whether pixel (u, v) lies at least the minimum distance inside the silhouette
// (inner_distance: distance of each pixel to the nearest background pixel;
// empty when the test is off).
inline bool FarFromBoundary(const cv::Mat& inner_distance, double min_px,
                            const Eigen::Vector2d& uv) {
  if (inner_distance.empty()) return true;
  const int c = PixelIndex(uv.x()), r = PixelIndex(uv.y());
  if (c < 0 || r < 0 || c >= inner_distance.cols || r >= inner_distance.rows) return false;
  return inner_distance.at<float>(r, c) >= min_px;
}

EdgeOutcome ProcessEdge(const FrameObservation& frame, const std::vector<ViewProjector>& projectors,
                        const std::vector<cv::Mat>& inner_distances,
                        const std::vector<Eigen::Vector3d>& centres, const VoxelGrid& grid,
                        const BoundingEdge& edge, const CspOptions& options, EdgeScratch* scratch,
                        ColoredSurfacePoint* csp) {
  const int num_views = static_cast<int>(frame.cameras.size());
  const double length = edge.length_m();
  const int n = std::max(1, static_cast<int>(std::ceil(length / options.sample_spacing_m)));
  const int n_vis =
      options.visibility_spacing_m > 0
          ? std::min(
                n, std::max(1, static_cast<int>(std::ceil(length / options.visibility_spacing_m))))
          : n;
  scratch->samples += n;
  scratch->visible.assign(static_cast<size_t>(n_vis) * num_views, 2);  // 2 = not computed
  scratch->variances.clear();
  double best = 1e300;
  int best_views = 0;
  Eigen::Vector3d best_position = Eigen::Vector3d::Zero();
  Eigen::Vector3f best_color = Eigen::Vector3f::Zero();
  for (int i = 0; i < n; ++i) {
    const double t = edge.start_m + (i + 0.5) * length / n;
    const Eigen::Vector3d p = edge.PointAt(t);
    const int j = std::min(n_vis - 1, static_cast<int>((i + 0.5) * n_vis / n));
    const Eigen::Vector3d p_vis =
        n_vis == n ? p : edge.PointAt(edge.start_m + (j + 0.5) * length / n_vis);
    Eigen::Vector3f colors[64];
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    int count = 0;
    bool near_boundary = false;
    for (int l = 0; l < num_views && count < 64; ++l) {
      if (l == edge.camera) continue;
      Eigen::Vector2d uv;
      if (!projectors[l].Project(p, &uv)) continue;
      const PreparedCamera& cam = frame.cameras[l];
      if (!cam.camera.InImage(uv)) continue;
      uint8_t& vis = scratch->visible[static_cast<size_t>(j) * num_views + l];
      if (vis == 2) {
        ++scratch->visibility_tests;
        vis = VisibleThroughHull(grid, p_vis, centres[l], options.visibility_start_offset_voxels);
      }
      if (!vis) continue;
      // A seeing view that reads the sample's color near its silhouette
      // boundary makes the whole sample unscored: dropping only that view
      // would compare variances over different view sets along the edge.
      if (!FarFromBoundary(inner_distances[l], options.min_boundary_distance_px, uv)) {
        near_boundary = true;
        break;
      }
      colors[count] = BilinearColor(cam.color_rgb, uv.x(), uv.y());
      sum += colors[count];
      ++count;
    }
    if (near_boundary || count < options.min_views) continue;
    const Eigen::Vector3f mean = sum / static_cast<float>(count);
    double variance = 0;
    for (int c = 0; c < count; ++c) variance += (colors[c] - mean).squaredNorm();
    variance /= count;
    scratch->variances.push_back(variance);
    if (variance < best) {
      best = variance;
      best_views = count;
      best_position = p;
      best_color = mean;
    }
  }
  if (scratch->variances.empty()) return EdgeOutcome::kTooFewViews;
  csp->position_in_world = best_position;
  csp->color_rgb = best_color;
  csp->camera = edge.camera;
  csp->color_variance = best;
  csp->num_views = best_views;
  if (best > options.max_color_variance) return EdgeOutcome::kHighVariance;
  if (static_cast<int>(scratch->variances.size()) >= options.min_samples_for_distinctiveness &&
      options.max_best_to_median_variance_ratio < 1.0) {
    std::vector<double>& v = scratch->variances;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    const double median = v[v.size() / 2];
    if (best >= options.max_best_to_median_variance_ratio * median ||
        median - best < options.min_variance_contrast) {
      return EdgeOutcome::kNotDistinctive;
    }
  }
  return EdgeOutcome::kCsp;
}

}  // namespace

Status CspOptions::Check() const {
  if (!(sample_spacing_m > 0)) {
    return Status::Error("CspOptions.sample_spacing_m: expected > 0 metres, got " +
                         std::to_string(sample_spacing_m));
  }
  if (min_views < 1) {
    return Status::Error("CspOptions.min_views: expected >= 1, got " + std::to_string(min_views));
  }
  if (!(max_color_variance >= 0)) {
    return Status::Error("CspOptions.max_color_variance: expected >= 0");
  }
  if (!(max_best_to_median_variance_ratio > 0)) {
    return Status::Error("CspOptions.max_best_to_median_variance_ratio: expected > 0");
  }
  if (!(visibility_start_offset_voxels >= 0)) {
    return Status::Error("CspOptions.visibility_start_offset_voxels: expected >= 0");
  }
  if (!(min_variance_contrast >= 0)) {
    return Status::Error("CspOptions.min_variance_contrast: expected >= 0");
  }
  if (!(min_boundary_distance_px >= 0) || min_boundary_distance_px > 100) {
    return Status::Error("CspOptions.min_boundary_distance_px: expected a value in [0, 100], got " +
                         std::to_string(min_boundary_distance_px));
  }
  if (!(visibility_spacing_m >= 0)) {
    return Status::Error("CspOptions.visibility_spacing_m: expected >= 0");
  }
  return Status::Ok();
}

StatusOr<CspResult> ExtractColoredSurfacePoints(const FrameObservation& frame,
                                                const VisualHull& hull,
                                                const BoundingEdgeResult& edges,
                                                const CspOptions& options) {
  const auto start = Clock::now();
  SFSAT_RETURN_IF_ERROR(options.Check());
  const int num_views = static_cast<int>(frame.cameras.size());
  std::vector<ViewProjector> projectors;
  std::vector<Eigen::Vector3d> centres;
  for (int l = 0; l < num_views; ++l) {
    const PreparedCamera& cam = frame.cameras[l];
    if (cam.color_rgb.empty()) {
      return Status::Error("ExtractColoredSurfacePoints: camera '" + cam.camera.name +
                           "' has no color image (PrepareOptions.prepare_color was false)");
    }
    projectors.emplace_back(cam.camera);
    centres.push_back(cam.camera.CenterInWorld());
  }
  for (const BoundingEdge& e : edges.edges) {
    if (e.camera < 0 || e.camera >= num_views) {
      return Status::Error("ExtractColoredSurfacePoints: an edge names view " +
                           std::to_string(e.camera) + " but the frame has " +
                           std::to_string(num_views) + " cameras");
    }
  }
  // Distance of every silhouette pixel to the background (0 on background).
  std::vector<cv::Mat> inner_distances(num_views);
  if (options.min_boundary_distance_px > 0) {
    ParallelFor(num_views, NumWorkers(options.num_threads, num_views), [&](int64_t l, int) {
      const cv::Mat& mask = frame.cameras[l].mask;
      if (mask.type() != CV_8UC1 || mask.empty()) return;
      // Pixels outside the image count as background (a 1-pixel zero border).
      cv::Mat padded;
      cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
      cv::Mat distance;
      cv::distanceTransform(padded, distance, cv::DIST_L2, cv::DIST_MASK_3);
      inner_distances[l] = distance(cv::Rect(1, 1, mask.cols, mask.rows)).clone();
    });
  }
  CspResult result;
  result.num_edges = static_cast<int>(edges.edges.size());
  result.num_csps_per_view.assign(num_views, 0);
  const int64_t num_edges = result.num_edges;
  std::vector<EdgeOutcome> outcomes(num_edges);
  std::vector<ColoredSurfacePoint> candidates(num_edges);
  const int workers = NumWorkers(options.num_threads, num_edges);
  std::vector<EdgeScratch> scratch(workers);
  ParallelFor(num_edges, workers, [&](int64_t i, int worker) {
    outcomes[i] = ProcessEdge(frame, projectors, inner_distances, centres, hull.grid,
                              edges.edges[i], options, &scratch[worker], &candidates[i]);
    candidates[i].edge = static_cast<int>(i);
  });
  for (const EdgeScratch& s : scratch) {
    result.num_samples += s.samples;
    result.num_visibility_tests += s.visibility_tests;
  }
  for (int64_t i = 0; i < num_edges; ++i) {
    switch (outcomes[i]) {
      case EdgeOutcome::kCsp:
        result.points.push_back(candidates[i]);
        ++result.num_csps_per_view[candidates[i].camera];
        break;
      case EdgeOutcome::kTooFewViews:
        ++result.num_rejected_too_few_views;
        break;
      case EdgeOutcome::kHighVariance:
        ++result.num_rejected_high_variance;
        break;
      case EdgeOutcome::kNotDistinctive:
        ++result.num_rejected_not_distinctive;
        break;
    }
  }
  result.num_csps = static_cast<int>(result.points.size());
  result.time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

std::vector<Eigen::Vector3f> ColorSurfaceVoxels(const FrameObservation& frame,
                                                const VisualHull& hull, double start_offset_voxels,
                                                int num_threads,
                                                std::vector<int>* views_per_voxel) {
  const size_t n = hull.surface_voxels.size();
  std::vector<Eigen::Vector3f> colors(n, Eigen::Vector3f::Constant(0.5f));
  std::vector<int> counts(n, 0);
  std::vector<ViewProjector> projectors;
  std::vector<Eigen::Vector3d> centres;
  for (const PreparedCamera& cam : frame.cameras) {
    projectors.emplace_back(cam.camera);
    centres.push_back(cam.camera.CenterInWorld());
  }
  ParallelFor(static_cast<int64_t>(n), NumWorkers(num_threads, n), [&](int64_t i, int) {
    const Eigen::Vector3d p = hull.grid.Center(hull.surface_voxels[i]);
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    int count = 0;
    for (size_t l = 0; l < frame.cameras.size(); ++l) {
      const PreparedCamera& cam = frame.cameras[l];
      if (cam.color_rgb.empty()) continue;
      Eigen::Vector2d uv;
      if (!projectors[l].Project(p, &uv) || !cam.camera.InImage(uv)) continue;
      if (!VisibleThroughHull(hull.grid, p, centres[l], start_offset_voxels)) continue;
      sum += BilinearColor(cam.color_rgb, uv.x(), uv.y());
      ++count;
    }
    if (count > 0) colors[i] = sum / static_cast<float>(count);
    counts[i] = count;
  });
  if (views_per_voxel) *views_per_voxel = std::move(counts);
  return colors;
}

}  // namespace sfsat
