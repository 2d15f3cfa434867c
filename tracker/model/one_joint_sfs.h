// Articulated SFS across time for one joint (Cheung et al. Part II §2.2, Part I
// §5.5-5.6; docs/algorithms.md §5): a sequence of a modeling exercise, in which
// one joint of an otherwise still body moves, seen as a one-joint articulated
// object: a base part (the body; it may sway a little) and a moving part (the
// whole straight limb for a shoulder or hip, the forearm or shin for an elbow or
// knee), joined at an unknown point.
//
// Rounds until the labels settle (max_rounds):
//  1. The base motion of every frame j from the reference frame 0: rigid
//     alignment (tracker/align/rigid_alignment.h) of the reference frame's CSPs
//     labelled base and frame j's CSPs consistent with the base; in the first
//     round all of them (the base dominates), every round started from the
//     identity (the base only sways). The frames are independent and align
//     num_threads at a time.
//  2. Labels of the reference CSPs: a point is on the moving part when, moved by
//     the base motions, it lands outside some silhouette of some frame by more
//     than outside_silhouette_px, and (from the second round on) the moving
//     part's motions explain it better (sum of squared silhouette excess over the
//     frames). Frame j's CSPs are on the moving part when the base motion, mapped
//     back, leaves them outside a reference silhouette by more than
//     outside_silhouette_px.
//     When the first round's base motions turn by more than max_base_turn_deg,
//     the alignment followed the moving part (the upper body of the waist
//     exercise, the larger part): the labels and the motions swap roles and the
//     base aligns afresh.
//  3. The moving part's motion of every frame: rigid alignment of the moving
//     reference CSPs and frame j's moving CSPs, in the first round frame by
//     frame from the constant-velocity prediction of its motion relative to the
//     base, later from the last estimate (independently).
//  4. The joint from the relative motions (joint_from_motions.h): a point for a
//     ball joint, an axis for a hinge with the centre where the moving limb's
//     long axis (through the middle of its points' extent) meets it; frames whose motions disagree
//     with the joint are dropped.
//
// Reads only images, masks and calibration (never gt/). World metres.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"
#include "tracker/align/rigid_alignment.h"
#include "tracker/model/joint_from_motions.h"
#include "tracker/model/reference_frame_alignment.h"
#include "tracker/model/rigid_frame.h"
#include "tracker/model/turntable_input.h"

namespace sfsat {

struct OneJointOptions {
  RigidFrameOptions frames;
  RigidAlignmentOptions alignment;  // both parts' alignments
  JointSolveOptions joint;
  // A point moved by a part's motion that lands farther than this outside a
  // silhouette is not explained by that motion there. The base's alignment is
  // good to about a pixel and real silhouettes are noisy by one or two (3 px
  // mislabels the base under the `realistic` noise profile); a moving limb
  // leaves its silhouette by tens.
  double outside_silhouette_px = 5.0;
  // Segmentation and alignment rounds; the rounds stop early when at most
  // label_change_fraction of the reference points change part.
  int max_rounds = 3;
  double label_change_fraction = 0.01;
  // Fewer moving reference points than this is an error: nothing moves, or the
  // part is too small to align.
  int min_moving_points = 30;
  // The base only sways: a first-round base motion that turns further than this
  // followed the moving part instead (see the header); a final one that does is
  // refused (the subject does not stand still).
  double max_base_turn_deg = 5.0;
  // The fraction of (base point, frame) pairs the final base motions keep inside
  // every silhouette of the frame (within outside_silhouette_px): below it the
  // subject does not stand still apart from one joint, and the run is refused.
  double min_base_explained_fraction = 0.9;
  // Hinges whose moving part lies along the axis: points of either part within
  // this distance of the other part are the boundary whose extent along the axis
  // picks the centre.
  double boundary_radius_m = 0.03;
  int num_threads = 2;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = OneJointOptions;
    v.Group("frames", &O::frames);
    v.Group("alignment", &O::alignment);
    v.Field("outside_silhouette_px", &O::outside_silhouette_px, "px",
            "a point moved by a part's motion farther than this outside a silhouette is not "
            "explained by that motion");
    v.Field("max_rounds", &O::max_rounds, "", "segmentation and alignment rounds at most");
    v.Field("label_change_fraction", &O::label_change_fraction, "",
            "stop when at most this fraction of the reference points change part");
    v.Field("min_moving_points", &O::min_moving_points, "",
            "fewer moving reference points is an error");
    v.Field("max_base_turn_deg", &O::max_base_turn_deg, "deg",
            "a first-round base motion turning further followed the moving part: the parts "
            "swap");
    v.Field("boundary_radius_m", &O::boundary_radius_m, "m",
            "hinges: the parts' boundary points lie within this distance of the other part");
    v.Field("min_base_explained_fraction", &O::min_base_explained_fraction, "",
            "refuse when the base motions keep fewer of the (base point, frame) pairs inside "
            "every silhouette");
    v.Group("joint", &O::joint);
    v.Field("num_threads", &O::num_threads, "",
            "frames prepared and aligned at a time, threads of the segmentation (the "
            "alignments' own threads are alignment.num_threads)");
  }
};

struct OneJointFrame {
  int frame = 0;  // index in the sequence
  Rigid3d base_from_reference;
  Rigid3d limb_from_reference;
  ReferenceAlignmentSummary base_alignment, limb_alignment;
  int num_base_csps = 0, num_limb_csps = 0;  // the frame's CSPs used per part
};

struct OneJointResult {
  JointEstimate joint;
  // The reference frame's CSPs (world metres, RGB [0, 1]) and their part.
  std::vector<ColoredSurfacePoint> reference_points;
  std::vector<uint8_t> moving;  // 1: moving part
  int num_moving = 0;
  std::vector<OneJointFrame> frames;  // frames[0] is the reference
  std::vector<double> label_changes;  // per round after the first
  int num_rounds = 0;
  int num_boundary_points = 0;  // of either part near the other
  // The (base point, frame) pairs the base motions keep inside every silhouette.
  double base_explained_fraction = 0;
  double prepare_time_s = 0, align_time_s = 0, total_time_s = 0;
};

using OneJointProgress = std::function<void(const std::string& message)>;

StatusOr<OneJointResult> EstimateOneJoint(const TurntableInput& input, JointKind kind,
                                          const OneJointOptions& options,
                                          const OneJointProgress& progress = nullptr);

}  // namespace sfsat
