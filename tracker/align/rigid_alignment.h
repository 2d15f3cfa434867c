// Rigid alignment of two frames of one rigid object (Cheung et al. Part I §3): the
// motion b_from_a (x_b = R x_a + t) that carries frame a's colored surface points
// onto frame b's silhouettes and colors, and frame b's back onto frame a's.
//
//  Forward: each CSP (W, mu) of frame a, moved by the motion and projected into
//  camera k of frame b where it is visible: sqrt(tau) d_b^k and c_b^k - mu.
//  Backward: each CSP of frame b, moved by the inverse motion, into the cameras of
//  frame a.
//
// The residuals, image sampler, LM and outer loop are the articulated aligner's
// (tracker/align/alignment_loop.h) on a one-part chain (KinematicChain::RigidBody):
// a rigid body is a one-part articulated model. The motion is parameterised about
// the centroid c of frame a's CSPs, x_b = R(a) (x_a - c) + c + t with angle-axis a,
// so that rotation and translation are well separated.
//
// Visibility, the reverse approach (Part I §3): instead of moving the point, move
// the camera. A point x_a of frame a moved into frame b is visible in camera k of b
// when it projects into that camera's image and is visible at time a from the
// virtual camera centre b_from_a^-1 C^k = R^T (C^k - t), tested against frame a's
// own visual hull (tracker/align/reverse_visibility.h: the march of
// tracker/sfs/hull_visibility.h started visibility_start_offset_voxels out, mostly
// decided by per-camera hull depth maps). The backward term tests frame b's points
// against frame b's hull from the centres b_from_a C^k of frame a's cameras. The
// flags are recomputed at each outer iteration and held fixed within an LM run.
//
// Units: metres, radians; pixels for silhouette distances, RGB [0, 1] colors.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"
#include "tracker/align/alignment_costs.h"
#include "tracker/align/alignment_loop.h"
#include "tracker/align/packed_camera_image.h"
#include "tracker/sfs/camera_frame.h"
#include "tracker/sfs/colored_surface_points.h"
#include "tracker/sfs/frame_hull.h"
#include "tracker/sfs/occupancy_bricks.h"
#include "tracker/sfs/visual_hull.h"

namespace sfsat {

struct RigidAlignmentOptions {
  bool use_forward = true;     // frame a's CSPs into frame b's images
  bool use_backward = true;    // frame b's CSPs into frame a's images
  bool use_silhouette = true;  // distance-to-silhouette residuals
  bool use_color = true;       // color residuals
  // Weight of the squared silhouette distance (pixels^2) against the squared
  // color difference (RGB [0, 1]), as the articulated aligner's. Larger trusts
  // outlines more than texture; the silhouette term alone is ambiguous under
  // motions that keep the points inside the other frame's silhouettes, which the
  // color term resolves on texture.
  double tau = 0.005;
  // See tracker/align/alignment_costs.h.
  double boundary_offset_px = kDefaultBoundaryOffsetPx;
  // Visibility is recomputed this many times at most; each time one LM run.
  int max_outer_iterations = 5;
  // LM iterations per outer iteration. More converges further from a poor start.
  int max_lm_iterations = 50;
  // Stop the outer loop when no state entry moved more than this (rad or m).
  double outer_step_tolerance = 1e-6;
  // Stop the outer loop, before its next LM run, when the last run converged and
  // at most this fraction of the visibility flags (point, camera) changed with the
  // refresh: 0 stops only when the next run would solve exactly the same problem.
  double outer_visibility_change = 0.0;
  // LM stops when the relative cost decrease of an iteration falls below this
  // (Ceres' function_tolerance).
  double function_tolerance = 1e-6;
  // The visibility march starts this many voxels from the point towards the
  // (virtual) camera centre: a CSP sits on the hull's surface, in or next to an
  // occupied voxel (as CspOptions::visibility_start_offset_voxels).
  double visibility_start_offset_voxels = 2.0;
  // Threads that evaluate the residuals and test visibility.
  int num_threads = 1;
  // The LM solver of each run, as ArticulatedAlignmentOptions::solver.
  AlignmentSolver solver = AlignmentSolver::kDenseLm;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = RigidAlignmentOptions;
    v.Field("use_forward", &O::use_forward, "", "the forward term: frame a's CSPs into frame b");
    v.Field("use_backward", &O::use_backward, "", "the backward term: frame b's CSPs into frame a");
    v.Field("use_silhouette", &O::use_silhouette, "", "distance-to-silhouette residuals");
    v.Field("use_color", &O::use_color, "", "color residuals");
    v.Field("tau", &O::tau, "RGB²/px²",
            "weight of the squared silhouette distance against the squared color difference");
    v.Field("boundary_offset_px", &O::boundary_offset_px, "px",
            "the silhouette edge lies this far past the last foreground pixel centre");
    v.Field("max_outer_iterations", &O::max_outer_iterations, "",
            "visibility refreshes, each followed by one LM run");
    v.Field("max_lm_iterations", &O::max_lm_iterations, "", "LM iterations per run");
    v.Field("outer_step_tolerance", &O::outer_step_tolerance, "rad or m",
            "stop refreshing when no state entry moved more than this");
    v.Field("outer_visibility_change", &O::outer_visibility_change, "",
            "stop refreshing when the last LM run converged and at most this fraction of the "
            "visibility flags changed");
    v.Field("function_tolerance", &O::function_tolerance, "",
            "LM stops when an iteration lowers the cost by less than this fraction");
    v.Field("visibility_start_offset_voxels", &O::visibility_start_offset_voxels, "voxels",
            "the visibility march starts this far from the point towards the camera");
    v.Field("num_threads", &O::num_threads, "", "threads of the evaluations and visibility");
    v.Field("solver", &O::solver, "", "the LM solver (as the articulated aligner's)");
  }
};

using RigidAlignmentSummary = AlignmentSummary;

// One frame of a rigid alignment; everything must outlive the call.
struct RigidAlignmentFrame {
  // The prepared cameras: distance transforms and colors (PrepareFrame).
  const FrameObservation* observation = nullptr;
  // PackFrameImages(*observation), or null to pack them in the call (the results
  // are the same).
  const std::vector<PackedCameraImage>* packed = nullptr;
  // The frame's own visual hull (with its surface voxels): the visibility of its
  // points.
  const VisualHull* hull = nullptr;
  // PackOccupancy(hull->grid), or null to pack it in the call (the same results).
  const OccupancyBricks* bricks = nullptr;
  // The frame's CSPs (positions in the frame's world, colors).
  const std::vector<ColoredSurfacePoint>* csps = nullptr;
};

// The frame of a ComputeFrameHull result (which must outlive it).
RigidAlignmentFrame RigidAlignmentFrameOf(const HullResult& result,
                                          const std::vector<PackedCameraImage>* packed = nullptr,
                                          const OccupancyBricks* bricks = nullptr);

// The reverse-approach visibility (see the top): whether point_in_a, a point of
// frame a on or near its hull, moved by b_from_a is seen at time b from the camera
// centre camera_centre_in_b, decided at time a from the virtual centre
// b_from_a^-1 camera_centre_in_b against frame a's hull. Occlusion only: whether
// the point projects into the camera's image is the caller's test.
bool VisibleAfterMotion(const VoxelGrid& hull_a, const Rigid3d& b_from_a,
                        const Eigen::Vector3d& point_in_a,
                        const Eigen::Vector3d& camera_centre_in_b, double start_offset_voxels);

// Aligns frame a to frame b, starting from and updating *b_from_a. Fails when a
// frame lacks what an enabled term needs (CSPs, hull, prepared images) or when no
// point is visible.
StatusOr<RigidAlignmentSummary> AlignRigid(const RigidAlignmentFrame& a,
                                           const RigidAlignmentFrame& b,
                                           const RigidAlignmentOptions& options, Rigid3d* b_from_a);

// Aligns frame a's points to frame b by a rotation about a fixed point alone (the
// limb of a one-joint object turning about its joint): b_from_a is
//   body_b_from_a * T(p) R T(-p),
// p = pivot_in_a (frame a's world), R = *rotation_in_a (frame a's axes), with the
// body motion held fixed and R estimated, starting from and updating
// *rotation_in_a. The residuals, visibility and loop are AlignRigid's, on a
// two-part chain whose base block is held constant. The caller gives the points
// of the turning part as a.csps (and b.csps when the backward term is on).
StatusOr<RigidAlignmentSummary> AlignRigidAboutPoint(const RigidAlignmentFrame& a,
                                                     const RigidAlignmentFrame& b,
                                                     const RigidAlignmentOptions& options,
                                                     const Rigid3d& body_b_from_a,
                                                     const Eigen::Vector3d& pivot_in_a,
                                                     Eigen::Quaterniond* rotation_in_a);

}  // namespace sfsat
