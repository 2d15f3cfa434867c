// One frame of a rigidly moving subject, prepared once for rigid alignment
// (tracker/align/rigid_alignment.h, docs/algorithms.md §3) in either of its two
// roles: as the reference frame a (its CSPs move into the other frame, its images
// take the other frame's CSPs mapped back, its hull decides the forward
// visibility) or as the frame b aligned to a reference (the other way round).
// Everything the aligner reads is built once here: the prepared and packed
// images, the hull with its surface voxels and occupancy bricks, the CSPs (an
// even subsample), and the hull centroid that starts the coarse search.
//
// Reads only images, masks and calibration (never gt/). World metres, colors
// RGB [0, 1].
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/camera/rig.h"
#include "core/util/status.h"
#include "tracker/align/packed_camera_image.h"
#include "tracker/align/rigid_alignment.h"
#include "tracker/sfs/frame_hull.h"
#include "tracker/sfs/occupancy_bricks.h"

namespace sfsat {

struct RigidFrameOptions {
  // The frame's SFS: image preparation (distance transforms and smoothed colors
  // for the costs), its own visual hull (visibility and centroid, 1 cm: the hull
  // only has to occlude), bounding edges from every second boundary pixel and
  // the CSPs on them.
  HullPipelineOptions sfs = [] {
    HullPipelineOptions s;
    s.hull.voxel_size_m = 0.01;
    s.edges.boundary_step_px = 2;
    s.color_surface_voxels = false;
    return s;
  }();
  // At most this many CSPs (an even subsample, in edge order) are the frame's
  // points in either role; 0 keeps all. The alignment's cost grows linearly
  // with it; a few thousand pin six degrees of freedom down.
  int max_points = 3000;
  // A frame with fewer CSPs is refused: the alignment would be unconstrained.
  int min_points = 10;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Group("sfs", &RigidFrameOptions::sfs);
    v.Field("max_points", &RigidFrameOptions::max_points, "",
            "CSPs per frame used by the alignment, 0 all (`--max-points`)");
    v.Field("min_points", &RigidFrameOptions::min_points, "", "a frame with fewer CSPs is refused");
  }
};

struct RigidFrame {
  int frame = 0;  // index in the sequence
  // The frame's SFS: prepared cameras (observation), its hull, CSPs (the
  // bounding edges are dropped once the CSPs are found).
  HullResult sfs;
  std::vector<PackedCameraImage> packed;  // PackFrameImages(sfs.observation)
  OccupancyBricks bricks;                 // PackOccupancy(sfs.hull.grid)
  Eigen::Vector3d hull_centroid_m = Eigen::Vector3d::Zero();
  // The frame's points in either role: RigidFrameOptions::max_points of the
  // CSPs, evenly subsampled in edge order, colors clamped to [0, 1].
  std::vector<ColoredSurfacePoint> points;
  int num_csps_found = 0;  // before the subsample

  // The frame as AlignRigid takes it (pointers into this frame).
  RigidAlignmentFrame AlignmentFrame() const;
};

// Prepares frame `frame` (its index in the sequence, for messages) from its
// images (CV_8UC3 BGR) and masks (CV_8UC1 0 / 255), one per camera of rig.
// Errors name the frame: an empty silhouette, an empty hull, too few CSPs, and
// whatever PrepareFrame refuses. reuse (optional): the packed images of a frame
// no longer needed, whose buffers are reused (allocating and page-faulting them
// costs more than packing); the result is the same either way.
StatusOr<RigidFrame> PrepareRigidFrame(int frame, const CameraRig& rig,
                                       const std::vector<cv::Mat>& images_bgr,
                                       const std::vector<cv::Mat>& masks,
                                       const RigidFrameOptions& options,
                                       std::vector<PackedCameraImage>* reuse = nullptr);

}  // namespace sfsat
