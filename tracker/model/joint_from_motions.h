// A joint from the motions of the two parts it connects (Cheung et al. Part I
// §5.5, docs/algorithms.md §5): with N_j = M_base,j^-1 M_limb,j the motion of the
// moving part relative to the base in frame j (both parts' motions from the
// reference frame), a joint centre X stays put under every N_j:
//
//   N_j X = X   <=>   (R_j - I) X = -t_j   for every frame j,
//
// solved by linear least squares over the frames. A ball joint (shoulder, hip)
// turns about at least two axes, so the stacked system has rank 3 and gives a
// point. A hinge (elbow, knee) turns about one axis a: the system has rank 2, its
// null space is a, and the joint is the point of the axis line nearest to a
// given point (the boundary between the two parts' points).
//
// Frames whose motions disagree with the joint (a moving part lost by its
// alignment) are dropped. The start is robust: the joint of every pair of
// frames, scored by its median residual |N_j X - X| over all frames (least
// median of squares); the frames within outlier_factor times the best median
// (and outlier_floor_mm) are solved together, then, while the worst frame kept
// lies beyond that limit of the new median, the solve repeats without it.
//
// Conditioning: the singular values of the stacked system (rank), and the range
// of motion (the largest relative rotation), over the frames kept. An exercise
// whose joint they do not determine is refused with a message that says which
// one is missing.
//
// Units: metres, degrees where named.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"

namespace sfsat {

enum class JointKind { kBall, kHinge };
const char* JointKindName(JointKind kind);

struct JointSolveOptions {
  // The largest relative rotation must reach this: a limb that hardly moves
  // does not locate its joint.
  double min_range_deg = 15.0;
  // A ball joint needs its smallest singular value at least this fraction of
  // the largest (rotations about two or more axes); a hinge needs its middle
  // one at least this fraction.
  double min_singular_ratio = 0.05;
  // Outlier frames (see the header).
  double outlier_factor = 3.0;
  double outlier_floor_mm = 10.0;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Field("min_range_deg", &JointSolveOptions::min_range_deg, "deg",
            "the moving part must turn at least this far relative to the base");
    v.Field("min_singular_ratio", &JointSolveOptions::min_singular_ratio, "",
            "singular values below this fraction of the largest do not count for the rank");
    v.Field("outlier_factor", &JointSolveOptions::outlier_factor, "",
            "frames whose joint residual exceeds this many times the median are dropped");
    v.Field("outlier_floor_mm", &JointSolveOptions::outlier_floor_mm, "mm",
            "... and this distance");
  }
};

struct JointConditioning {
  double range_deg = 0;                                       // largest relative rotation angle
  Eigen::Vector3d singular_values = Eigen::Vector3d::Zero();  // descending
  int rank = 0;              // singular values above min_singular_ratio of the largest
  int num_frames = 0;        // motions given
  std::vector<int> dropped;  // indices into the motions given: outlier frames
};

struct JointEstimate {
  JointKind kind = JointKind::kBall;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  // in the reference frame
  // Hinges: the unit axis of rotation (sign: the mean relative rotation turns
  // positively about it). Ball joints: the axis of the largest relative rotation.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  JointConditioning conditioning;
  // RMS over the frames kept of |N_j X - X| (mm): how far the estimate is from a
  // joint both motions agree on.
  double residual_rms_mm = 0;
};

// Where a hinge's centre lies on its axis: the moving part is a limb whose long
// axis passes through the joint, so the centre is the axis point nearest to the
// limb's long axis: the principal direction of its points, through the middle of
// their extent (10th to 90th percentile) across it in the direction of the
// hinge axis, which does not depend on how densely either side of the limb is
// sampled. When the limb is nearly parallel to the hinge axis, the middle of the
// boundary points' extent along the axis is used.
struct HingeLocator {
  Eigen::Vector3d limb_centroid_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d limb_direction = Eigen::Vector3d::UnitZ();  // unit
  std::vector<Eigen::Vector3d> limb_points_m;                 // the moving part's points
  std::vector<Eigen::Vector3d> boundary_points_m;             // of both parts near the other
};

// relative[j] = N_j (see the header); hinge: where the centre lies on the axis
// (ignored for ball joints). Errors: fewer than 2 motions, a range of motion
// below min_range_deg, a rank below the kind's.
StatusOr<JointEstimate> SolveJointFromMotions(JointKind kind, const std::vector<Rigid3d>& relative,
                                              const HingeLocator& hinge,
                                              const JointSolveOptions& options = {});

// The points, their centroid and principal direction (unit); at least 2.
HingeLocator LimbLine(const std::vector<Eigen::Vector3d>& limb_points_m);

}  // namespace sfsat
