// The articulated model (format v1): what the tracker tracks with.
//
// A model is a tree of rigid parts joined by ball or hinge joints, a cloud of
// colored surface points segmented into those parts, and the reference images
// (color + silhouette + calibration) the model was built from, which the
// backward error term projects into (Cheung et al. Part II §3.2; docs/algorithms.md).
// The modeling pipeline and the oracle (metrics/oracle) both write it; the
// tracker reads it. On disk it is a directory (docs/model_format.md):
//
//   <model>/model.json          format "sfsat-articulated-model", version 1: parts,
//                               joints, DOF layout, torso pivot, reference cameras,
//                               provenance
//   <model>/points.ply          surface points: x y z (m), red green blue (uchar), part
//   <model>/intri.yml, extri.yml  calibration of the reference cameras (EasyMocap layout)
//   <model>/images/<cam>.png    reference color images (8-bit RGB on disk)
//   <model>/masks/<cam>.png     reference silhouettes (0 / 255)
//
// Conventions (docs/design.md, Conventions): metres and radians; world frame Z up. Everything
// geometric (points, joint positions, hinge axes, the torso pivot) is expressed in
// the reference frame: world coordinates at the pose the model was built in. A
// state of all zeros is that reference pose. In memory, reference images are
// CV_8UC3 BGR and masks CV_8UC1 0/255; point colors are RGB in [0, 1].
//
// DOF layout (the state vector of core/model/kinematic_chain.h): the root part
// (torso) first, 6 values: angle-axis (3, radians, reference world axes, about the
// torso pivot) then translation of the pivot (3, metres); then one block per joint
// in the order of `joints`: 3 values (angle-axis, reference world axes) for a ball
// joint, 1 value (angle about the hinge axis, radians) for a hinge. The paper's
// default (9 parts, 8 joints) has 6 + 4*3 + 4*1 = 22 DOF.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/camera/rig.h"
#include "core/util/status.h"

namespace sfsat {

inline constexpr const char* kArticulatedModelFormatName = "sfsat-articulated-model";
inline constexpr int kArticulatedModelFormatVersion = 1;

// A rigid part. Parts are listed parents-first; the first part is the root (torso).
struct ModelPart {
  int id = 0;         // positive, unique; the label of its points (body_model.h ids
                      // for the default body: 1 torso ... 9 right_shin)
  std::string name;   // "left_upper_arm"
  int parent_id = 0;  // id of the parent part; 0 for the root
};

enum class JointType { kBall, kHinge };
const char* JointTypeName(JointType type);  // "ball" / "hinge"

// The joint that attaches a part to its parent. Every non-root part has exactly one.
struct ModelJoint {
  std::string role;       // canonical role ("left_elbow") or a free name
  int child_part_id = 0;  // the part this joint moves; its parent is the parent part
  JointType type = JointType::kBall;
  Eigen::Vector3d position_in_reference_m = Eigen::Vector3d::Zero();
  // Hinge only: unit axis in reference world axes; the angle is right-handed about it.
  Eigen::Vector3d hinge_axis_in_reference = Eigen::Vector3d::UnitX();

  int dof() const { return type == JointType::kBall ? 3 : 1; }
};

// One block of the state vector.
struct DofBlock {
  std::string name;  // "torso" or the joint's role
  int offset = 0;
  int size = 0;
};

// A point carried by a part that is not a joint (a wrist, an ankle, the head top):
// tracked and scored like a joint position, never a DOF. Optional; the oracle writes
// the wrists, ankles and head so end-effector error can be measured.
struct ModelEndSite {
  std::string role;  // canonical role ("left_wrist")
  int part_id = 0;   // the part that carries it
  Eigen::Vector3d position_in_reference_m = Eigen::Vector3d::Zero();
};

struct ModelPoint {
  Eigen::Vector3d position_in_reference_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d color_rgb = Eigen::Vector3d::Zero();  // [0, 1]
  int part_id = 0;
};

// Most DOFs on the kinematic chain from the root to any one part: the torso's 6
// plus the DOFs of every joint on the way (a ball joint 3, a hinge 1). The tracker's
// residuals are sized for at most this many (tracker/align/part_points_cost.h);
// the default body's longest chain has 10. Validate() refuses a model beyond it.
inline constexpr int kMaxModelPathDof = 32;

struct ArticulatedModel {
  std::vector<ModelPart> parts;    // parents-first, parts[0] is the root
  std::vector<ModelJoint> joints;  // one per non-root part; order = DOF block order
  // The torso rotates about this point (reference frame); the torso translation
  // DOFs move it. The paper's eq. (1) is the special case pivot = origin.
  Eigen::Vector3d torso_pivot_in_reference_m = Eigen::Vector3d::Zero();
  std::vector<ModelEndSite> end_sites;  // optional
  std::vector<ModelPoint> points;

  // Reference views: one image and mask per camera of reference_cameras, same order.
  CameraRig reference_cameras;
  std::vector<cv::Mat> reference_images;  // CV_8UC3 BGR
  std::vector<cv::Mat> reference_masks;   // CV_8UC1 0/255

  nlohmann::json provenance;  // who built it, from what (sequence, frame, options)

  int FindPart(int part_id) const;               // index into parts, or -1
  int FindJoint(const std::string& role) const;  // index into joints, or -1
  int FindJointOfPart(int child_part_id) const;  // index into joints, or -1
  // The state layout described above; valid only for a model that passes Validate().
  std::vector<DofBlock> DofLayout() const;
  int NumDof() const;

  // Structural checks (tree, ids, joint per part, unit hinge axes, kinematic chains
  // of at most kMaxModelPathDof DOFs, finite values, point labels, image count and
  // sizes). The message names the offending field,
  // e.g. "joints[3].hinge_axis: expected a unit vector".
  Status Validate() const;
};

// The paper's default model structure (body_model.h): 9 parts with their canonical
// ids and names, 8 joints (shoulders and hips ball, elbows and knees hinge) in
// TrackerJointTable() order. Joint positions, hinge axes and the pivot are left at
// zero / +X for the caller to fill; no points or images.
ArticulatedModel DefaultBodyModelStructure();

// The default structure with trunk segments (body_model.h) at the given torso joint
// roles, bottom up (e.g. {"spine", "chest"}): parts torso, then segment k (id
// kFirstTrunkSegmentPartId + k, name TrunkSegmentPartName(role), parent the part
// before it), then the default's limbs, the arms hanging off the last segment;
// joints: one ball joint per segment with its role, then the default's 8. 22 + 3
// DOF per segment. No roles: DefaultBodyModelStructure().
ArticulatedModel TrunkSegmentBodyModelStructure(const std::vector<std::string>& trunk_roles);

}  // namespace sfsat
