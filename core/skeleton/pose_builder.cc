#include "core/skeleton/pose_builder.h"

#include <cassert>

namespace sfsat {

SkeletonPose PoseFromRoleRotations(
    const Skeleton& skeleton, const std::map<int, Eigen::Quaterniond>& joint_delta_in_world_axes,
    const Eigen::Vector3d& root_translation_m) {
  SkeletonPose pose = SkeletonPose::Rest(skeleton.num_joints());
  pose.root_translation = root_translation_m;
  const std::vector<Rigid3d> world_from_joint_rest = skeleton.WorldFromJointRest();
  for (const auto& [joint, delta] : joint_delta_in_world_axes) {
    assert(joint >= 0 && joint < skeleton.num_joints());
    if (joint < 0 || joint >= skeleton.num_joints()) continue;
    const Eigen::Quaterniond& a = world_from_joint_rest[joint].rotation;
    pose.local_rotations[joint] = (a.conjugate() * delta.normalized() * a).normalized();
  }
  return pose;
}

std::map<int, Eigen::Quaterniond> RoleRotationsFromPose(const Skeleton& skeleton,
                                                        const SkeletonPose& pose) {
  std::map<int, Eigen::Quaterniond> deltas;
  const std::vector<Rigid3d> world_from_joint_rest = skeleton.WorldFromJointRest();
  for (int i = 0; i < skeleton.num_joints(); ++i) {
    const Eigen::Quaterniond local = i < static_cast<int>(pose.local_rotations.size())
                                         ? pose.local_rotations[i].normalized()
                                         : Eigen::Quaterniond::Identity();
    const Eigen::Quaterniond& a = world_from_joint_rest[i].rotation;
    deltas[i] = (a * local * a.conjugate()).normalized();
  }
  return deltas;
}

StatusOr<SkeletonPose> PoseFromRoleNameRotations(
    const Skeleton& skeleton,
    const std::map<std::string, Eigen::Quaterniond>& role_delta_in_world_axes,
    const Eigen::Vector3d& root_translation_m) {
  std::map<int, Eigen::Quaterniond> by_index;
  for (const auto& [role, delta] : role_delta_in_world_axes) {
    const int joint = skeleton.FindRole(role);
    if (joint < 0) return Status::Error("pose: the skeleton has no joint with role '" + role + "'");
    by_index[joint] = delta;
  }
  return PoseFromRoleRotations(skeleton, by_index, root_translation_m);
}

}  // namespace sfsat
