// One frame of a sequence through the SFS stages: prepare the cameras, carve
// the visual hull, compute bounding edges and extract CSPs (Cheung et al. Part I
// §2).
// Reads only images, masks and calibration (never gt/). Used by `sfsat hull`
// and `sfsat eval hull`.
#pragma once

#include <nlohmann/json.hpp>

#include "core/sequence/sequence.h"
#include "core/util/status.h"
#include "tracker/sfs/bounding_edges.h"
#include "tracker/sfs/camera_frame.h"
#include "tracker/sfs/colored_surface_points.h"
#include "tracker/sfs/visual_hull.h"

namespace sfsat {

struct HullPipelineOptions {
  PrepareOptions prepare;
  VisualHullOptions hull;
  BoundingEdgeOptions edges;  // its bounding_box, when unset, is the hull's box
  CspOptions csps;
  // What to compute: the caller's choice, not configuration keys.
  bool compute_edges = true;
  bool compute_csps = true;  // needs compute_edges
  // Color the hull's surface voxels (mean of the views that see each one).
  bool color_surface_voxels = true;

  // The stages' defaults with a program's resolution: the voxel edge of the hull
  // and the step along the silhouette contours that casts bounding edges (how many
  // CSP candidates a frame has). Each program states its pair once.
  static HullPipelineOptions AtResolution(double voxel_size_m, int boundary_step_px);

  Status Check() const;

  // The configuration keys (`sfs.*` of sfsat hull and sfsat track;
  // core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Group("prepare", &HullPipelineOptions::prepare);
    v.Group("hull", &HullPipelineOptions::hull);
    v.Group("edges", &HullPipelineOptions::edges);
    v.Group("csps", &HullPipelineOptions::csps);
  }
};

struct HullResult {
  int frame = 0;
  FrameObservation observation;
  VisualHull hull;
  BoundingEdgeResult edges;
  CspResult csps;
  std::vector<Eigen::Vector3f> surface_voxel_colors;  // RGB [0, 1], one per surface voxel
  double read_time_s = 0;
  double color_time_s = 0;
  // The depth maps + packed occupancy that CSP extraction and the surface-voxel
  // colors share (hull_depth_map.h), built once; not part of either's time.
  double visibility_index_time_s = 0;
  double total_time_s = 0;
};

// Runs the stages on one frame of an opened sequence.
StatusOr<HullResult> ComputeFrameHull(const SequenceReader& sequence, int frame,
                                      const HullPipelineOptions& options);

// The same on in-memory inputs (images may be empty when colors are not needed).
StatusOr<HullResult> ComputeFrameHull(const CameraRig& rig, const std::vector<cv::Mat>& images_bgr,
                                      const std::vector<cv::Mat>& masks,
                                      const HullPipelineOptions& options);

// OK when the hull has an occupied voxel. Otherwise an error saying that the
// silhouettes of the hull's views have no common point in the bounding volume:
// what empty masks give, and a calibration that does not match the images (a
// camera facing away from the subject, absurd distortion). Nothing computed from
// such a frame (surface, CSPs, a tracked pose) can be right, so the hull and
// track commands stop on it.
Status CheckHullNotEmpty(const VisualHull& hull);

// Counts, timings and options as JSON with unit-suffixed keys (summary.json).
nlohmann::json HullSummaryJson(const HullResult& result, const HullPipelineOptions& options);

}  // namespace sfsat
