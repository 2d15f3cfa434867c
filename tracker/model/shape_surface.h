// The body shape of Part II §2.3 (docs/algorithms.md §4, §6.4): the centres of the
// refined hull's surface voxels, each with its outward normal and a color.
//
// Normal: the direction away from the occupied mass around the voxel, minus the
// sum of the offsets to the occupied voxels within normal_radius_voxels (a
// smoothed occupancy gradient), normalised.
//
// Color: from the views, over all frames, that see the voxel best. A view (a
// camera of one frame, moved to the reference time by that frame's motion, as
// in hull_refinement.h) is a candidate when the voxel centre projects into its
// image inside its silhouette and faces it (cosine between the normal and the
// direction to the camera at least min_facing_cosine); candidates are taken
// best-facing first, and the first num_best_views that see the voxel (the
// segment to the camera, started visibility_start_offset_voxels out, crosses no
// occupied voxel of the refined hull) give the color, averaged with their
// cosines as weights from the unsmoothed 8-bit images (bilinear). A voxel no
// view sees keeps 0.5 grey and num_views 0.
//
// Units: world metres of the reference frame; colors RGB [0, 1].
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera/camera.h"
#include "core/util/status.h"
#include "tracker/sfs/visual_hull.h"

namespace sfsat {

struct ShapeSurfaceOptions {
  // Radius (voxels) of the neighbourhood whose occupancy gives the normal:
  // larger is smoother, smaller follows thin parts (fingers, a forearm's edge).
  int normal_radius_voxels = 2;
  // Views averaged per voxel: more averages noise and shading changes away,
  // fewer keeps texture sharp.
  int num_best_views = 3;
  // Views seeing the surface more obliquely than this cosine are not used:
  // grazing views smear the texture and mix in the background.
  double min_facing_cosine = 0.3;
  // The visibility march starts this many voxels from the surface voxel.
  double visibility_start_offset_voxels = 2.0;
  int num_threads = 2;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = ShapeSurfaceOptions;
    v.Field("normal_radius_voxels", &O::normal_radius_voxels, "voxels",
            "neighbourhood of the occupancy normal: larger is smoother");
    v.Field("num_best_views", &O::num_best_views, "", "views averaged per surface voxel");
    v.Field("min_facing_cosine", &O::min_facing_cosine, "",
            "views more oblique than this cosine are not used");
    v.Field("visibility_start_offset_voxels", &O::visibility_start_offset_voxels, "voxels",
            "the visibility march starts this far from the voxel");
    v.Field("num_threads", &O::num_threads, "", "threads");
  }
};

// One color view: a camera already moved to the reference time and its frame's
// image (CV_8UC3 BGR) and mask (CV_8UC1).
struct ColorView {
  Camera camera;
  cv::Mat image_bgr;
  cv::Mat mask;
};

struct ShapeSurface {
  std::vector<Eigen::Vector3d> positions_m;  // surface voxel centres, hull.surface_voxels order
  std::vector<Eigen::Vector3d> normals;      // outward, unit
  std::vector<Eigen::Vector3f> colors_rgb;   // [0, 1]
  std::vector<int> num_views;                // views averaged (0: not seen, grey)
  int num_unseen = 0;
  double time_s = 0;
};

// Needs hull.surface_voxels (VisualHullOptions.compute_surface).
StatusOr<ShapeSurface> ComputeShapeSurface(const VisualHull& hull,
                                           const std::vector<ColorView>& views,
                                           const ShapeSurfaceOptions& options);

// Outward normal of the surface voxel (see the header comment); zero when the
// neighbourhood is balanced (an isolated voxel).
Eigen::Vector3d SurfaceVoxelNormal(const VoxelGrid& grid, const Eigen::Vector3i& voxel,
                                   int radius_voxels);

}  // namespace sfsat
