// Visual hull refinement (Cheung et al. Part II §2.3, Part I §4; docs/algorithms.md
// §4): with the motions M_j = frame_j_from_reference known, every silhouette
// S_j^k is an extra camera at the reference time with projection P^k M_j, so
// the reference frame's grid is carved by all K x J silhouettes at once. The
// carver is the single-frame one (tracker/sfs/visual_hull.h: coarse to fine,
// centre or conservative footprints, a tolerance of missed views) fed with
// K x J views whose cameras are moved by the motions.
//
// The result is far tighter than one frame's hull and, with exact silhouettes
// and motions, still contains the subject: its volume can only shrink as views
// are added. Real silhouettes have holes and a calibration off by a pixel, so
// VisualHullOptions.max_missed_views keeps a voxel that at most m of the K x J
// silhouettes miss.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/camera/rig.h"
#include "core/geometry/rigid3.h"
#include "core/util/status.h"
#include "tracker/sfs/silhouette_view.h"
#include "tracker/sfs/visual_hull.h"

namespace sfsat {

// The K x J views, frame-major (view j * K + k is camera k of frame j): camera k
// of rig with cam_from_world^k * frame_from_reference[j], and masks[j][k].
// Errors: counts that disagree (named), a mask of the wrong type or size.
StatusOr<std::vector<SilhouetteView>> RefinementViews(
    const CameraRig& rig, const std::vector<std::vector<cv::Mat>>& masks,
    const std::vector<Rigid3d>& frame_from_reference);

// Carves the reference frame's grid with RefinementViews (see above).
StatusOr<VisualHull> RefineVisualHull(const CameraRig& rig,
                                      const std::vector<std::vector<cv::Mat>>& masks,
                                      const std::vector<Rigid3d>& frame_from_reference,
                                      const VisualHullOptions& options);

}  // namespace sfsat
