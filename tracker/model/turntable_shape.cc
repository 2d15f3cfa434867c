#include "tracker/model/turntable_shape.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/util/format_fixed.h"
#include "core/util/parallel_for.h"
#include "tracker/model/hull_refinement.h"
#include "tracker/sfs/silhouette_cone_box.h"

namespace sfsat {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Median over the CSPs of the RMS color difference (RGB [0, 1]) to the other
// CSPs within radius_m: near 0 on uniformly colored surfaces (shading aside),
// large on texture. CSPs without a neighbour are left out.
double LocalColorContrast(const std::vector<ColoredSurfacePoint>& csps, double radius_m) {
  std::vector<double> per_point;
  const double r2 = radius_m * radius_m;
  for (size_t i = 0; i < csps.size(); ++i) {
    double sum = 0;
    int count = 0;
    for (size_t j = 0; j < csps.size(); ++j) {
      if (i == j || (csps[i].position_in_world - csps[j].position_in_world).squaredNorm() > r2) {
        continue;
      }
      sum += (csps[i].color_rgb - csps[j].color_rgb).cast<double>().squaredNorm();
      ++count;
    }
    if (count > 0) per_point.push_back(std::sqrt(sum / count));
  }
  if (per_point.empty()) return 0.0;
  std::nth_element(per_point.begin(), per_point.begin() + per_point.size() / 2, per_point.end());
  return per_point[per_point.size() / 2];
}

// The self-checks of the header comment, as messages for people.
std::vector<std::string> ShapeWarnings(const TurntableShape& shape,
                                       const TurntableShapeOptions& options) {
  std::vector<std::string> warnings;
  const TurntableAlignment& a = shape.alignment;
  if (shape.reference_local_contrast < options.warn_min_local_contrast) {
    warnings.push_back(
        "nearly untextured subject: neighbouring CSPs of the reference frame differ in color by " +
        FormatFixed(shape.reference_local_contrast, 3) + " RMS (median, RGB [0, 1]), less than " +
        FormatFixed(options.warn_min_local_contrast, 3) +
        ": the color term constrains the motions only at color borders and shading, and a "
        "motion that keeps the points inside the silhouettes (mostly a turn about the "
        "vertical axis) is fixed by the silhouettes alone (the paper's ambiguous case)");
  }
  if (shape.median_csps_per_frame < options.warn_min_csps_per_frame) {
    warnings.push_back(
        "few colored surface points: " + FormatFixed(shape.median_csps_per_frame, 0) +
        " per frame (median), fewer than " + std::to_string(options.warn_min_csps_per_frame) +
        ": the alignment rests on few points");
  }
  if (a.coarse_search && a.coarse_search->ambiguity_ratio < options.warn_max_ambiguity_ratio) {
    const CoarseYawSearchResult& c = *a.coarse_search;
    warnings.push_back("ambiguous first step: the coarse yaw search's best candidate (" +
                       FormatFixed(c.candidates[c.best].final_yaw_deg, 1) + " deg) costs only " +
                       FormatFixed(c.ambiguity_ratio, 2) +
                       "x less than a different yaw: the turntable's speed is not determined");
  }
  const LoopClosureReport& loop = a.loop_closure;
  if (loop.applied && (loop.max_edge_rotation_deg_after > options.warn_max_edge_rotation_deg ||
                       loop.max_edge_translation_mm_after > options.warn_max_edge_translation_mm)) {
    warnings.push_back("the alignments disagree: after loop closure the edge from frame " +
                       std::to_string(loop.worst_edge_from_frame) + " to frame " +
                       std::to_string(loop.worst_edge_to_frame) + " is still off by " +
                       FormatFixed(loop.max_edge_rotation_deg_after, 2) + " deg / " +
                       FormatFixed(loop.max_edge_translation_mm_after, 1) + " mm (more than " +
                       FormatFixed(options.warn_max_edge_rotation_deg, 2) + " deg / " +
                       FormatFixed(options.warn_max_edge_translation_mm, 1) +
                       " mm): some motions are wrong");
  }
  const SilhouetteCoverage& coverage = shape.coverage;
  if (coverage.mean_fraction < options.warn_min_coverage) {
    warnings.push_back("the refined hull fills only " +
                       FormatFixed(100.0 * coverage.mean_fraction, 1) +
                       " % of the silhouettes on average (less than " +
                       FormatFixed(100.0 * options.warn_min_coverage, 0) +
                       " %): silhouette holes and noise or a calibration error carve it; a "
                       "tolerance of missed views (max_missed_views) keeps more");
  }
  return warnings;
}

}  // namespace

Status TurntableShapeOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(frames.Check().WithContext("frames"));
  SFSAT_RETURN_IF_ERROR(alignment.Check().WithContext("alignment"));
  SFSAT_RETURN_IF_ERROR(refinement.Check().WithContext("refinement"));
  if (!refinement.compute_surface) {
    return Status::Error("refinement.compute_surface: the shape needs the surface voxels");
  }
  if (tolerant_max_missed_views < 0) {
    return Status::Error("tolerant_max_missed_views: expected >= 0 (0: no tolerant hull)");
  }
  SFSAT_RETURN_IF_ERROR(surface.Check().WithContext("surface"));
  if (!(warn_min_local_contrast >= 0)) {
    return Status::Error("warn_min_local_contrast: expected >= 0");
  }
  if (warn_min_csps_per_frame < 0) return Status::Error("warn_min_csps_per_frame: expected >= 0");
  if (!(warn_max_ambiguity_ratio >= 1)) {
    return Status::Error("warn_max_ambiguity_ratio: expected >= 1");
  }
  if (!(warn_max_edge_rotation_deg > 0) || !(warn_max_edge_translation_mm > 0)) {
    return Status::Error("warn_max_edge_rotation_deg, warn_max_edge_translation_mm: expected > 0");
  }
  if (!(warn_min_coverage >= 0 && warn_min_coverage <= 1)) {
    return Status::Error("warn_min_coverage: expected a fraction in [0, 1]");
  }
  return Status::Ok();
}

SilhouetteCoverage ComputeSilhouetteCoverage(const VisualHull& hull,
                                             const std::vector<SilhouetteView>& views,
                                             int views_per_frame, int num_threads) {
  const auto start = Clock::now();
  SilhouetteCoverage coverage;
  std::vector<double> fractions(views.size(), 0.0);
  const double half_voxel = 0.5 * hull.grid.voxel_size_m;
  ParallelFor(
      static_cast<int64_t>(views.size()),
      NumWorkers(num_threads, static_cast<int64_t>(views.size())), [&](int64_t v, int) {
        const SilhouetteView& view = views[v];
        const ViewProjector projector(view.camera);
        const double f = std::max(view.camera.intrinsics.fx, view.camera.intrinsics.fy);
        cv::Mat covered = cv::Mat::zeros(view.mask.size(), CV_8UC1);
        for (const Eigen::Vector3i& voxel : hull.surface_voxels) {
          const Eigen::Vector3d p = hull.grid.Center(voxel);
          Eigen::Vector2d uv;
          if (!projector.Project(p, &uv)) continue;
          // The voxel's footprint, at least one pixel.
          const double h = std::max(0.5, half_voxel * f / projector.ToCamera(p).z());
          const int c0 = std::max(0, PixelIndex(std::clamp(uv.x() - h, -1e6, 1e6)));
          const int c1 = std::min(covered.cols - 1, PixelIndex(std::clamp(uv.x() + h, -1e6, 1e6)));
          const int r0 = std::max(0, PixelIndex(std::clamp(uv.y() - h, -1e6, 1e6)));
          const int r1 = std::min(covered.rows - 1, PixelIndex(std::clamp(uv.y() + h, -1e6, 1e6)));
          for (int r = r0; r <= r1; ++r) {
            uint8_t* row = covered.ptr<uint8_t>(r);
            for (int c = c0; c <= c1; ++c) row[c] = 255;
          }
        }
        const int foreground = cv::countNonZero(view.mask);
        cv::Mat both;
        cv::bitwise_and(covered, view.mask, both);
        fractions[v] =
            foreground > 0 ? static_cast<double>(cv::countNonZero(both)) / foreground : 1.0;
      });
  coverage.min_fraction = 1.0;
  double sum = 0;
  for (size_t v = 0; v < views.size(); ++v) {
    sum += fractions[v];
    if (fractions[v] < coverage.min_fraction || coverage.min_view < 0) {
      coverage.min_fraction = fractions[v];
      coverage.min_view = static_cast<int>(v);
    }
    if (v % views_per_frame == 0) coverage.frame_mean.push_back(0.0);
    coverage.frame_mean.back() += fractions[v] / views_per_frame;
  }
  coverage.mean_fraction = views.empty() ? 0.0 : sum / static_cast<double>(views.size());
  coverage.time_s = SecondsSince(start);
  return coverage;
}

StatusOr<TurntableShape> BuildTurntableShape(const TurntableInput& input,
                                             const TurntableShapeOptions& options,
                                             const ShapeProgress& progress) {
  const auto start = Clock::now();
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("turntable shape options"));
  SFSAT_RETURN_IF_ERROR(ValidateTurntableInput(input));
  const auto say = [&](const std::string& message) {
    if (progress.stage) progress.stage(message);
  };
  TurntableShape shape;
  for (const TurntableFrameImages& f : input.frames) shape.frames.push_back(f.frame);
  const int num_frames = static_cast<int>(input.frames.size());
  const CameraRig& rig = input.rig();

  say("aligning " + std::to_string(num_frames) + " frames to frame " +
      std::to_string(shape.frames[0]));
  const RigidFramePreparer prepare = [&](int index, std::vector<PackedCameraImage>* reuse) {
    const TurntableFrameImages& f = input.frames[index];
    return PrepareRigidFrame(f.frame, f.rig, f.images_bgr, f.masks, options.frames, reuse);
  };
  SFSAT_ASSIGN_OR_RETURN(shape.alignment,
                         AlignTurntable(num_frames, prepare, options.alignment, progress.frames));
  std::vector<Rigid3d> motions;
  std::vector<std::vector<cv::Mat>> masks;
  std::vector<double> csp_counts;
  for (int j = 0; j < num_frames; ++j) {
    motions.push_back(shape.alignment.frames[j].frame_from_reference);
    masks.push_back(input.frames[j].masks);
    csp_counts.push_back(shape.alignment.frames[j].num_csps);
  }
  std::nth_element(csp_counts.begin(), csp_counts.begin() + num_frames / 2, csp_counts.end());
  shape.median_csps_per_frame = csp_counts[num_frames / 2];
  shape.reference_local_contrast =
      LocalColorContrast(shape.alignment.frames[0].csps, options.local_contrast_radius_m);

  say("carving the refined hull with " + std::to_string(num_frames * rig.size()) + " views");
  SFSAT_ASSIGN_OR_RETURN(const std::vector<SilhouetteView> views,
                         RefinementViews(rig, masks, motions));
  auto refine_start = Clock::now();
  // One search region for both hulls: the box of the silhouette cones (of an
  // even subset of the views, silhouette_view.h), which leaving views out
  // would have to enumerate.
  VisualHullOptions strict = options.refinement;
  if (!strict.bounding_box) {
    SFSAT_ASSIGN_OR_RETURN(
        const std::optional<Eigen::AlignedBox3d> box,
        SilhouetteConeBoundingBox(views, 0, strict.outside_image, strict.world_limit_m));
    if (!box) {
      return Status::Error("the refined hull is empty: the silhouette cones of the " +
                           std::to_string(num_frames) +
                           " frames do not meet under the recovered motions");
    }
    strict.bounding_box = *box;
    strict.bounding_box->min().array() -= strict.bounding_box_padding_m;
    strict.bounding_box->max().array() += strict.bounding_box_padding_m;
  }
  StatusOr<VisualHull> hull = CarveVisualHull(views, strict);
  if (!hull.ok()) return hull.status().WithContext("refined hull");
  shape.hull = std::move(*hull);
  shape.refine_time_s = SecondsSince(refine_start);
  if (shape.hull.num_occupied_voxels == 0) {
    return Status::Error("the refined hull is empty: the silhouettes of the " +
                         std::to_string(num_frames) +
                         " frames have no common volume under the recovered motions");
  }
  if (options.tolerant_max_missed_views > 0) {
    VisualHullOptions tolerant = strict;
    tolerant.max_missed_views = options.tolerant_max_missed_views;
    refine_start = Clock::now();
    StatusOr<VisualHull> carved = CarveVisualHull(views, tolerant);
    if (!carved.ok()) return carved.status().WithContext("tolerant refined hull");
    shape.tolerant_hull = std::move(*carved);
    shape.tolerant_refine_time_s = SecondsSince(refine_start);
  }

  say("coloring " + std::to_string(shape.hull.num_surface_voxels) + " surface voxels");
  std::vector<ColorView> color_views;
  for (int j = 0; j < num_frames; ++j) {
    for (int k = 0; k < rig.size(); ++k) {
      color_views.push_back({views[j * rig.size() + k].camera, input.frames[j].images_bgr[k],
                             input.frames[j].masks[k]});
    }
  }
  SFSAT_ASSIGN_OR_RETURN(shape.surface,
                         ComputeShapeSurface(shape.hull, color_views, options.surface));
  shape.coverage =
      ComputeSilhouetteCoverage(shape.hull, views, rig.size(), options.refinement.num_threads);
  shape.warnings = ShapeWarnings(shape, options);
  shape.total_time_s = SecondsSince(start);
  return shape;
}

}  // namespace sfsat
