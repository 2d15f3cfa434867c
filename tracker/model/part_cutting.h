// The body's surface points cut into the model's parts by planes (Cheung et al.
// Part II §2.4, docs/modeling.md "Merge"), given the merged joint skeleton
// (skeleton_merge.h) and the refined hull (turntable_shape.h), all in the
// model's reference frame:
//  - arm: a plane through the shoulder, swept about it in the plane spanned by
//    the body's up and outward (left for the left arm) axes, normal
//    n = cos(a) out + sin(a) up for a in [arm_sweep_min_deg, arm_sweep_max_deg];
//    the plane that cuts the fewest occupied hull voxels within arm_cut_radius_m
//    of the shoulder (the armpit) is kept, among those that leave the elbow at
//    least arm_min_elbow_clearance of the upper arm's length beyond them. Arm points lie on its
//    outer side and farther out than arm_min_lateral_fraction of the shoulder's distance from the
//    body's midline (the head and neck never count), and are connected to the elbow through such
//    voxels of the hull (a thigh beside a hanging hand is not).
//  - legs, among the points that are not an arm's: two planes through the hips
//    tilted leg_plane_deg from the horizontal, normal
//    n = -cos(leg_plane_deg) up + sin(leg_plane_deg) out (the leg's side of the
//    groin), and the vertical plane halfway between the hips; the leg is the
//    part of that region connected to the knee.
//  - elbow and knee: the plane through the joint perpendicular to the upper arm
//    or thigh splits each limb into its two parts.
// Everything else is the torso (head included, as in the paper).
//
// A point takes the part of its hull voxel (the points are the hull's surface
// voxel centres). Part ids are those of core/skeleton/body_model.h (1 torso ... 9 right_shin).
// Units: metres, degrees where named.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "core/util/status.h"
#include "tracker/model/skeleton_merge.h"
#include "tracker/sfs/visual_hull.h"

namespace sfsat {

struct PartCuttingOptions {
  double arm_sweep_min_deg = -10.0;
  double arm_sweep_max_deg = 60.0;
  double arm_sweep_step_deg = 2.0;
  // Voxels farther than this from the shoulder do not count against a plane:
  // the sweep looks for the gap at the armpit, not for cuts through the legs.
  double arm_cut_radius_m = 0.15;
  double arm_min_elbow_clearance = 0.1;
  double arm_min_lateral_fraction = 0.5;
  double leg_plane_deg = 45.0;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = PartCuttingOptions;
    v.Field("arm_sweep_min_deg", &O::arm_sweep_min_deg, "deg",
            "the arm plane's sweep from (0: vertical; positive: the normal tilts up)");
    v.Field("arm_sweep_max_deg", &O::arm_sweep_max_deg, "deg", "... to");
    v.Field("arm_sweep_step_deg", &O::arm_sweep_step_deg, "deg", "... in steps of");
    v.Field("arm_cut_radius_m", &O::arm_cut_radius_m, "m",
            "hull voxels within this of the shoulder count against an arm plane");
    v.Field("arm_min_elbow_clearance", &O::arm_min_elbow_clearance, "",
            "an arm plane leaves the elbow at least this fraction of the upper arm beyond it");
    v.Field("arm_min_lateral_fraction", &O::arm_min_lateral_fraction, "",
            "arm points lie at least this fraction of the shoulder's distance out from the "
            "midline");
    v.Field("leg_plane_deg", &O::leg_plane_deg, "deg",
            "tilt of the planes through the hips from the horizontal");
  }
};

struct ArmCut {
  double angle_deg = 0;  // the kept plane's sweep angle
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int64_t voxels_cut = 0;  // hull voxels within half a voxel of it, inside the radius
  std::vector<std::pair<double, int64_t>> sweep;  // (angle deg, voxels cut) per candidate
};

struct PartCutting {
  std::vector<int> part_ids;  // per point, body_model.h ids
  ArmCut left_arm, right_arm;
  Eigen::Vector3d left_leg_normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_leg_normal = Eigen::Vector3d::Zero();
  // Index part id - 1 for the body parts; index kNumBodyParts: the trunk
  // segment (SplitTrunkAtSpine).
  std::vector<int> points_per_part;
};

StatusOr<PartCutting> CutIntoParts(const VoxelGrid& hull,
                                   const std::vector<Eigen::Vector3d>& points,
                                   const SkeletonJoints& joints, const BodyAxes& axes,
                                   const PartCuttingOptions& options);

// The trunk segment of a waist (beyond the paper): the torso points at or above
// the horizontal plane through the spine joint move to part
// kFirstTrunkSegmentPartId (torso_spine), as the oracle model splits its torso.
void SplitTrunkAtSpine(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& spine,
                       const BodyAxes& axes, PartCutting* cut);

}  // namespace sfsat
