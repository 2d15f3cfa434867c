// Retargeting a BVH clip onto an sfsat skeleton (an avatar) by joint-name map,
// with rest-pose correction.
//
// Method (world-space bone following):
//  1. BVH world transforms are computed per frame and at the BVH's rest pose
//     (all channels zero, or a frame of the clip: rest_frame), converted to sfsat axes (Y-up BVH:
//     (x, y, z)_bvh -> (x, -z, y); Z-up BVH: unchanged) and turned about the vertical so that the
//     BVH subject at rest faces where the target does at rest (+Y): the facing is
//     (left_hip - right_hip) x up (shoulders when the hips are not mapped).
//  2. For every mapped role r: the world rotation change of the BVH joint since
//     its rest pose, D(r, t) = R_bvh(r, t) * R_bvh_rest(r)^-1, and a rest-correction
//     K(r), the smallest rotation taking the target's rest bone direction onto the
//     BVH's rest bone direction (bone = joint -> joint of the canonical child role,
//     e.g. left_shoulder -> left_elbow, or the next mapped descendant role when
//     that bone has no length; roles without a bone inherit their parent's
//     correction; the feet only turn about the vertical, see feet_flat_at_rest).
//     The target joint's world rotation becomes W(r, t) = D(r, t) * K(r) * A(r),
//     A(r) its rest world rotation: its bone points exactly along the BVH bone and
//     its twist follows the BVH's. A BVH T-pose therefore maps onto a T-pose of an
//     A-pose avatar. Unmapped target joints keep their rest rotation relative to
//     their parent. Elbows and knees are then put onto the target's hinge axes
//     (project_hinges): the flexion goes to the hinge, the twist that places the
//     hinge axis goes to the upper arm or thigh, and the forearm's or shin's own
//     twist is dropped and measured. Local rotations come from
//     core/skeleton/pose_builder.h.
//  3. Root: the target pelvis follows the BVH pelvis position scaled by the ratio
//     of leg lengths (target / source, hip + shin), so strides fit the target's
//     legs; the horizontal trajectory is then placed (see HorizontalPlacement).
//  4. Ground (place_on_ground): a vertical correction so the feet stand on the
//     floor. Per frame, the foot clearance is the lowest height of a foot joint
//     (ankle/toe roles) above its own rest height; a flat foot in stance has
//     clearance 0, i.e. it is where the avatar's foot is at rest, so its sole
//     touches z = 0 when the rest pose stands on it. The correction follows the
//     floor: the lowest clearance within a sliding window (ground_window_s, the
//     span in which some foot is down in walking), averaged over the window again
//     so it varies slowly; this also removes the floor drift of real mocap (the
//     CMU clip's standing toe height varies by ~3 cm). ground_window_s = 0 gives
//     one offset for the whole clip instead (a low percentile of the clearance).
//  Retargeting only rotates joints: the target's bone lengths never change.
//
// Units: metres and seconds on the sfsat side; the BVH keeps its own units.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/bvh.h"
#include "core/skeleton/skeleton.h"
#include "core/util/status.h"

namespace sfsat {

enum class HorizontalPlacement {
  kCenterOnRest,  // centre of the clip's horizontal pelvis path at the rest pelvis
  kStartAtRest,   // first output frame's pelvis at the rest pelvis (horizontally)
  kKeepBvh,       // the BVH's own horizontal coordinates (scaled and turned)
};

struct RetargetOptions {
  // Canonical role ("left_elbow") -> BVH joint name. Roles that the target does
  // not have are ignored (listed in RetargetSummary::ignored_roles); "pelvis" is
  // required.
  std::map<std::string, std::string> role_to_bvh_joint;
  // Metres per BVH length unit. 0 = infer it from the rest poses (ratio of the
  // vertical extents of the mapped joints). It sets the root motion scale only
  // when scale_root_by_leg_ratio is off or the legs are not mapped (CMU: 0.05644).
  double bvh_units_to_m = 0.0;
  // The BVH is Y up (most files); false: Z up like sfsat.
  bool bvh_y_up = true;
  // Scale the root displacement by target leg length / BVH leg length (feet do
  // not slide on a target of other proportions). Off: by bvh_units_to_m.
  bool scale_root_by_leg_ratio = true;
  // Both rest poses stand on flat feet (true of CMU and most BVH rest poses):
  // the ankle's rest correction only turns the foot's heading and keeps the
  // target's own foot slope, so a flat BVH foot gives a flat target foot. Off:
  // the foot bone is aligned like the others (the target foot takes the BVH's
  // ankle -> toe slope, e.g. toes 2-3 cm up on the CMU clip).
  bool feet_flat_at_rest = true;
  // Turn the BVH about the vertical so its rest facing is the target's (+Y).
  bool align_facing = true;
  HorizontalPlacement horizontal_placement = HorizontalPlacement::kCenterOnRest;
  // Vertical correction so the feet stand on the ground (step 4 above); off:
  // the BVH's own heights (scaled), i.e. the BVH's ground at z = 0.
  bool place_on_ground = true;
  // Window of the floor-following correction, seconds. Longer: smoother and
  // closer to one offset, but slow floor drift in the data shows; it must span
  // a foot contact (flight phases longer than the window lift the floor).
  // 0 = one offset for the whole clip.
  double ground_window_s = 1.0;
  // With ground_window_s = 0: percentile (0..50) of the per-frame clearance put
  // at rest height; 0 = the lowest frame, a few percent ignores single dips.
  double ground_percentile = 5.0;
  // The source rest pose that bone directions are measured from: -1 = the zero
  // pose (all channels 0), else a source frame index (clips that start with a
  // T-pose, or rigs whose zero pose is not a pose at all, e.g. every bone up).
  int rest_frame = -1;
  // Put elbows and knees onto the target's hinge axes (core/skeleton/hinge_axis.h,
  // scenarios/bvh/hinge_projection.h): both bone directions are kept, the upper
  // arm or thigh takes the twist that makes the hinge reachable, and the
  // forearm's or shin's own twist, which a hinge cannot give, is dropped (and
  // measured: RetargetSummary::hinges). Off: the joints follow the source freely.
  bool project_hinges = true;
  // First BVH frame used (source frame index, counted from the clip's first frame).
  int first_frame = 0;
  // Output frames; -1 = as many as the clip holds from first_frame.
  int num_frames = -1;
  // Output frame rate; 0 = keep the BVH's. Other rates resample (slerp).
  double target_fps = 0.0;

  Status Check() const;
};

// What the hinge projection of one elbow or knee dropped over the clip (degrees).
struct RetargetHingeResidual {
  std::string role;
  double residual_rms_deg = 0.0;  // geodesic, lower segment: its twist about the bone
  double residual_max_deg = 0.0;
  double upper_twist_rms_deg = 0.0;  // twist moved into the upper arm / thigh
  double upper_twist_max_deg = 0.0;
  double direction_error_max_deg = 0.0;  // lower bone off its reachable cone (0 normally)
};

struct RetargetSummary {
  int num_frames = 0;
  double fps = 0.0;                         // of the output poses
  double root_scale = 0.0;                  // metres of target per BVH unit of root motion
  double units_to_m = 0.0;                  // explicit or inferred
  double leg_ratio = 0.0;                   // target leg (m) / BVH leg (units); 0 if unknown
  double facing_correction_deg = 0.0;       // turn about +Z applied to the BVH
  double ground_offset_m = 0.0;             // vertical correction (middle of its range)
  double ground_offset_range_m = 0.0;       // max - min of the correction over the clip
  std::vector<std::string> ignored_roles;   // mapped but absent from the target
  std::vector<std::string> unmapped_roles;  // roles of the target the map leaves out
  int rest_frame = -1;                      // as RetargetOptions::rest_frame
  std::vector<RetargetHingeResidual> hinges;
};

// Reads a joint map: YAML with
//   units_to_m: 0.05644      # optional, 0 or absent = infer
//   up_axis: y               # optional, y (default) or z
//   rest_pose: zero          # optional: zero (default) or a source frame number
//   hinges: project          # optional: project (default) or free
//   joints: {pelvis: Hips, left_knee: LeftKnee, ...}   # canonical role -> BVH name
// and an optional free-text `description`. Other options keep their defaults.
StatusOr<RetargetOptions> ReadRetargetMap(const std::string& yaml_path);

// The BVH clip as poses of `target` (one per output frame, see RetargetOptions).
// The summary as JSON (the sequence's provenance.motion_import), and as the lines
// printed on stderr by `sfsat render`.
nlohmann::json RetargetSummaryToJson(const RetargetSummary& summary);
std::string DescribeRetargetSummary(const RetargetSummary& summary);

StatusOr<std::vector<SkeletonPose>> RetargetBvh(const BvhMotion& bvh, const Skeleton& target,
                                                const RetargetOptions& options,
                                                RetargetSummary* summary = nullptr);

}  // namespace sfsat
