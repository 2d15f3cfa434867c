// Rigid alignment of a turntable sequence (Cheung et al. Part II §2.3,
// docs/algorithms.md §3): the motion of every frame j relative to the reference frame
// (the first), frame_from_reference = M_j, for a subject standing still on a
// turntable whose axis and speed are unknown.
//
// Order of work:
//  1. Frame j is aligned to the reference frame (reference_frame_alignment.h),
//     starting from the constant-velocity prediction of the two previous
//     estimates (M_j = M_{j-1} M_{j-2}^-1 M_{j-1}); the first step, whose
//     start nothing predicts, starts from the coarse yaw search
//     (coarse_yaw_search.h).
//  2. Beyond the paper, loop closure: a revolution comes back to its start, so
//     frame j is also aligned to frame j-1 (neighbour edges) and the first frame
//     to the last (the loop edge); a pose graph (pose_graph.h) over the
//     reference and neighbour edges spreads the disagreement over the sequence.
//     The loop edge's error (how far M_last disagrees with the alignment of the
//     first frame to the last) is reported before and after.
// Frames are prepared on demand (one ahead of the alignment, on its own
// thread) and dropped when no longer needed: the reference, the previous and
// the current frame are held at a time.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"
#include "tracker/model/coarse_yaw_search.h"
#include "tracker/model/pose_graph.h"
#include "tracker/model/reference_frame_alignment.h"
#include "tracker/model/rigid_frame.h"

namespace sfsat {

struct LoopClosureOptions {
  // Off: the motions are the direct alignments to the reference (the paper).
  bool enabled = true;
  // Align each frame to its predecessor as well. Without them the graph holds
  // only the reference edges and the loop edge.
  bool neighbour_edges = true;
  // Standard deviations of an edge's rotation (degrees) and of its translation
  // measured at the reference hull's centroid (mm): only their ratio matters
  // while every edge has the same.
  double rotation_sigma_deg = 0.2;
  double translation_sigma_mm = 1.0;
  PoseGraphOptions solver;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = LoopClosureOptions;
    v.Field("enabled", &O::enabled, "",
            "spread the revolution's loop error by a pose graph (`--no-loop-closure`)");
    v.Field("neighbour_edges", &O::neighbour_edges, "",
            "align each frame to its predecessor too (`--no-neighbour-edges`)");
    v.Field("rotation_sigma_deg", &O::rotation_sigma_deg, "deg",
            "standard deviation of an edge's rotation");
    v.Field("translation_sigma_mm", &O::translation_sigma_mm, "mm",
            "standard deviation of an edge's translation at the reference centroid");
    v.Group("solver", &O::solver);
  }
};

struct TurntableAlignmentOptions {
  RigidAlignmentOptions alignment;  // frame to frame (AlignRigid)
  CoarseYawSearchOptions coarse_search;
  // Start each frame from the constant-velocity prediction (true) or from the
  // previous frame's estimate (false).
  bool constant_velocity = true;
  LoopClosureOptions loop_closure;
  // Prepare the next frame on a second thread while the current one aligns.
  bool prepare_ahead = true;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = TurntableAlignmentOptions;
    v.Group("rigid", &O::alignment);
    v.Group("coarse_search", &O::coarse_search);
    v.Field("constant_velocity", &O::constant_velocity, "",
            "start each frame from the constant-velocity prediction (`--no-constant-velocity`)");
    v.Group("loop_closure", &O::loop_closure);
    v.Field("prepare_ahead", &O::prepare_ahead, "", "prepare the next frame on a second thread");
  }
};

struct TurntableFrameMotion {
  int frame = 0;  // index in the sequence
  // The direct alignment to the reference, and the final motion (after loop
  // closure; the same without it). The reference frame has the identity.
  Rigid3d direct_frame_from_reference;
  Rigid3d frame_from_reference;
  ReferenceAlignmentSummary alignment;  // of the direct alignment
  // The frame's SFS.
  int64_t num_hull_voxels = 0;
  int num_csps = 0;    // found
  int num_points = 0;  // used by the alignment
  double prepare_time_s = 0;
  // Every CSP found in the frame (its own world coordinates).
  std::vector<ColoredSurfacePoint> csps;
};

// An alignment of frame `to` to reference frame `from` (a pose-graph edge).
struct TurntableEdge {
  int from = 0;  // indices into TurntableAlignment::frames
  int to = 0;
  Rigid3d to_from_from;
  ReferenceAlignmentSummary alignment;
};

struct LoopClosureReport {
  bool applied = false;
  // The loop-closure error before: the measured motions composed around the
  // revolution (the first step, every neighbour edge, the loop edge back to the
  // reference; without neighbour edges the direct alignment of the last frame,
  // then the loop edge), which should give the identity: its rotation (deg)
  // and its displacement of the reference centroid (mm).
  double loop_rotation_deg_before = 0;
  double loop_translation_mm_before = 0;
  // After: the solved poses close the loop exactly, each edge giving a little;
  // the largest and RMS edge errors (EdgeError) say how much. Before: the same
  // errors at the direct alignments.
  double max_edge_rotation_deg_after = 0;
  double max_edge_translation_mm_after = 0;
  // Sequence indices of the frames of the edge with the largest rotation error
  // after (the direct alignment to the reference when from is the reference).
  int worst_edge_from_frame = 0;
  int worst_edge_to_frame = 0;
  double rms_edge_rotation_deg_before = 0;
  double rms_edge_translation_mm_before = 0;
  double rms_edge_rotation_deg_after = 0;
  double rms_edge_translation_mm_after = 0;
  int num_edges = 0;
  PoseGraphSummary solver;
};

struct TurntableAlignment {
  std::vector<TurntableFrameMotion> frames;  // frames[0] is the reference
  std::vector<TurntableEdge> neighbour_edges;
  std::optional<TurntableEdge> loop_edge;
  std::optional<CoarseYawSearchResult> coarse_search;
  LoopClosureReport loop_closure;
  Eigen::Vector3d reference_centroid_m = Eigen::Vector3d::Zero();
  double prepare_time_s = 0;  // summed over frames (overlaps the alignment)
  double align_time_s = 0;    // summed over alignments (with the coarse search)
  double total_time_s = 0;    // wall
};

// Prepares frame `index` (0 .. num_frames - 1, in sequence order; 0 is the
// reference), reusing the packed images in *reuse (PrepareRigidFrame; may be
// empty). Called from a second thread when prepare_ahead is on.
using RigidFramePreparer =
    std::function<StatusOr<RigidFrame>(int index, std::vector<PackedCameraImage>* reuse)>;
// Progress: (frames done, frames total) after each frame's alignments.
using AlignmentProgress = std::function<void(int done, int total)>;

StatusOr<TurntableAlignment> AlignTurntable(int num_frames, const RigidFramePreparer& prepare,
                                            const TurntableAlignmentOptions& options,
                                            const AlignmentProgress& progress = nullptr);

}  // namespace sfsat
