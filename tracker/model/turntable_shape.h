// The body shape from a turntable sequence (Cheung et al. Part II §2.3, the
// first stage of building the kinematic model; docs/algorithms.md §3-4, §6.4):
//  1. rigid alignment of every frame to the reference frame, with loop closure
//     (turntable_alignment.h);
//  2. visual hull refinement with all K x J silhouettes (hull_refinement.h),
//     strict by default, optionally also with a tolerance of missed views;
//  3. the colored, oriented surface voxel centres of the refined hull
//     (shape_surface.h);
//  4. self-checks that need no ground truth: how much of every silhouette the
//     refined hull still fills (wrong motions carve the hull thin, so its
//     projections stop filling the silhouettes), how distinct the coarse
//     search's winner was, how many CSPs the frames had and how varied their
//     colors: an untextured subject is the paper's ambiguous case, where the
//     color term cannot fix a rotation that keeps the silhouettes, and the
//     result says so in `warnings` instead of failing silently.
// Reads only images, masks and calibration (never gt/). Each option struct
// documents its defaults; the paper's choices are switches of
// TurntableAlignmentOptions (backward term, color term, loop closure, coarse
// search): the ablations are configurations.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/util/status.h"
#include "tracker/model/rigid_frame.h"
#include "tracker/model/shape_surface.h"
#include "tracker/model/turntable_alignment.h"
#include "tracker/model/turntable_input.h"
#include "tracker/sfs/visual_hull.h"

namespace sfsat {

struct TurntableShapeOptions {
  RigidFrameOptions frames;
  TurntableAlignmentOptions alignment;
  // The refined hull: the carver over the K x J views, 5 mm voxels (2.5 mm
  // costs ~8x the memory and ~4x the time), strict intersection, a voxel kept
  // when its footprint (the bounding rectangle of its projected cube) touches
  // a silhouette pixel in every view, with no margin. Why not the carver's own
  // defaults: a surface point lies on the outline of many of the K x J views,
  // and in each the pixel-centre sampling of the outline may cut it by up to
  // half a pixel (2.5 mm at 3.5 m), so the intersection of many views shrinks
  // a voxel-centre hull into the subject; footprints put that half pixel back.
  // A margin of 0.5 px (the single-frame default) contains the subject
  // (strictly, on clean renders) at the price of about one voxel of fat; the
  // measurements are in docs/modeling.md.
  VisualHullOptions refinement = [] {
    VisualHullOptions h;
    h.voxel_size_m = 0.005;
    h.carving = CarvingMode::kConservative;
    h.conservative_margin_px = 0.0;
    return h;
  }();
  // Also carve the tolerant hull, which keeps a voxel missed by at most this
  // many of the K x J silhouettes (holes in real silhouettes, a calibration off
  // by a pixel); 0 carves none. 4 of 240 keep the realistic noise profile's hull
  // whole (docs/modeling.md) for one more carve.
  int tolerant_max_missed_views = 4;
  ShapeSurfaceOptions surface;
  // Self-checks (see the header comment); each warns beyond its threshold.
  // The reference frame's local color contrast (the median over its CSPs of
  // the RMS color difference, RGB [0, 1], to the CSPs within
  // local_contrast_radius_m): about 0.02 on the plain avatar, 0.14 on the
  // textured default.
  double local_contrast_radius_m = 0.03;
  double warn_min_local_contrast = 0.05;
  int warn_min_csps_per_frame = 300;  // median CSPs per frame
  // CoarseYawSearchResult::ambiguity_ratio.
  double warn_max_ambiguity_ratio = 1.5;
  // The largest pose-graph edge error left after loop closure: 0.1-0.25 deg
  // on the clean and noisy 640x480 turntables, 0.5 deg at 320x240, 1 deg and
  // more when the motions are poorly determined (silhouettes alone on the
  // plain avatar).
  double warn_max_edge_rotation_deg = 1.0;
  double warn_max_edge_translation_mm = 5.0;
  // The refined hull's mean silhouette coverage (SilhouetteCoverage).
  double warn_min_coverage = 0.97;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = TurntableShapeOptions;
    v.Group("frames", &O::frames);
    v.Group("alignment", &O::alignment);
    v.Group("refinement", &O::refinement);
    v.Field("tolerant_max_missed_views", &O::tolerant_max_missed_views, "",
            "also carve the tolerant hull with this many missed views, 0 none "
            "(`--tolerant-missed-views`)");
    v.Group("surface", &O::surface);
    v.Field("local_contrast_radius_m", &O::local_contrast_radius_m, "m",
            "radius of the reference frame's local color contrast");
    v.Field("warn_min_local_contrast", &O::warn_min_local_contrast, "RGB",
            "warn below this local contrast (a nearly untextured subject)");
    v.Field("warn_min_csps_per_frame", &O::warn_min_csps_per_frame, "",
            "warn below this median of CSPs per frame");
    v.Field("warn_max_ambiguity_ratio", &O::warn_max_ambiguity_ratio, "",
            "warn when the coarse search's second minimum is within this ratio");
    v.Field("warn_max_edge_rotation_deg", &O::warn_max_edge_rotation_deg, "deg",
            "warn when a pose-graph edge is off by more than this after loop closure");
    v.Field("warn_max_edge_translation_mm", &O::warn_max_edge_translation_mm, "mm",
            "... or by more than this");
    v.Field("warn_min_coverage", &O::warn_min_coverage, "",
            "warn when the refined hull fills less of the silhouettes on average");
  }
};

// How much of each silhouette the refined hull fills: per view, the fraction of
// its foreground pixels covered by the projection of the hull's surface voxels.
struct SilhouetteCoverage {
  double mean_fraction = 0;        // over all K x J views
  double min_fraction = 0;         // the worst view
  int min_view = -1;               // its index (frame-major: j * K + k)
  std::vector<double> frame_mean;  // per frame, over its K views
  double time_s = 0;
};

struct TurntableShape {
  std::vector<int> frames;  // sequence indices, frames[0] the reference
  TurntableAlignment alignment;
  VisualHull hull;                          // refined with options.refinement
  std::optional<VisualHull> tolerant_hull;  // options.tolerant_max_missed_views > 0
  ShapeSurface surface;
  SilhouetteCoverage coverage;
  double reference_local_contrast = 0;  // see TurntableShapeOptions

  double median_csps_per_frame = 0;
  std::vector<std::string> warnings;
  double refine_time_s = 0;
  double tolerant_refine_time_s = 0;
  double total_time_s = 0;
};

// Stage messages and the alignment's per-frame progress (both optional).
struct ShapeProgress {
  std::function<void(const std::string& message)> stage;
  AlignmentProgress frames;
};

StatusOr<TurntableShape> BuildTurntableShape(const TurntableInput& input,
                                             const TurntableShapeOptions& options,
                                             const ShapeProgress& progress = {});

// The coverage of every view by a hull (see SilhouetteCoverage).
SilhouetteCoverage ComputeSilhouetteCoverage(const VisualHull& hull,
                                             const std::vector<SilhouetteView>& views,
                                             int views_per_frame, int num_threads);

// The effective options as JSON (config.json).

}  // namespace sfsat
