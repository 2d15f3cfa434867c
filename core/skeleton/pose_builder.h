// Poses from avatar-independent joint rotations.
//
// Motion scripts describe a joint's rotation relative to its parent in
// world-aligned axes at the rest pose ("raise the left arm by 90 deg about world
// +Y"), independent of how an avatar happens to orient its joint frames. With
// A_i the rotation of world_from_joint_rest[i] and Delta_i such a rotation, the
// skeleton's local rotation (skeleton.h) is
//   R_i = A_i^T * Delta_i * A_i,
// so that the world rotation change of joint i from rest is
//   D_i = D_parent * Delta_i        (D_root = Delta_root, about the root joint).
// Quaternions are Eigen (coefficients stored x, y, z, w; constructors take w first).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>

#include "core/skeleton/skeleton.h"
#include "core/util/status.h"

namespace sfsat {

// Joints absent from the map keep their rest rotation (Delta = identity).
// Indices outside [0, num_joints) are programmer errors (asserted).
SkeletonPose PoseFromRoleRotations(
    const Skeleton& skeleton, const std::map<int, Eigen::Quaterniond>& joint_delta_in_world_axes,
    const Eigen::Vector3d& root_translation_m);

// The inverse: Delta_i = A_i * R_i * A_i^T for every joint of the pose.
std::map<int, Eigen::Quaterniond> RoleRotationsFromPose(const Skeleton& skeleton,
                                                        const SkeletonPose& pose);

// Same as PoseFromRoleRotations, keyed by canonical role name ("left_elbow").
// Fails naming the role when the skeleton has no joint with that role.
StatusOr<SkeletonPose> PoseFromRoleNameRotations(
    const Skeleton& skeleton,
    const std::map<std::string, Eigen::Quaterniond>& role_delta_in_world_axes,
    const Eigen::Vector3d& root_translation_m);

}  // namespace sfsat
