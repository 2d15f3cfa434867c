#include "core/skeleton/skeleton.h"

#include <cmath>
#include <set>

#include "core/skeleton/body_model.h"

namespace sfsat {

Status Skeleton::Validate() const {
  if (joints_.empty()) return Status::Error("skeleton: no joints");
  std::set<std::string> names, roles;
  for (int i = 0; i < num_joints(); ++i) {
    const Joint& j = joints_[i];
    const std::string where = "skeleton: joint " + std::to_string(i) + " ('" + j.name + "')";
    if (j.name.empty()) return Status::Error(where + ": empty name");
    if (!names.insert(j.name).second) return Status::Error(where + ": duplicate name");
    if (i == 0 && j.parent != -1)
      return Status::Error(where + ": the first joint must be the root (parent -1)");
    if (i > 0 && (j.parent < 0 || j.parent >= i)) {
      return Status::Error(where + ": parent " + std::to_string(j.parent) +
                           " must be an earlier joint (parents-first order, single root)");
    }
    if (!j.role.empty()) {
      if (!IsCanonicalRole(j.role)) {
        return Status::Error(where + ": unknown role '" + j.role + "'");
      }
      if (!roles.insert(j.role).second) {
        return Status::Error(where + ": role '" + j.role + "' is used by another joint");
      }
    }
    const Rigid3d& rest = j.parent_from_joint_rest;
    if (!rest.translation.allFinite() || !rest.rotation.coeffs().allFinite() ||
        std::abs(rest.rotation.norm() - 1.0) > 1e-6) {
      return Status::Error(where +
                           ": parent_from_joint_rest must be finite with a unit quaternion");
    }
  }
  return Status::Ok();
}

int Skeleton::FindJoint(const std::string& name) const {
  for (int i = 0; i < num_joints(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return -1;
}

int Skeleton::FindRole(const std::string& role) const {
  if (role.empty()) return -1;
  for (int i = 0; i < num_joints(); ++i) {
    if (joints_[i].role == role) return i;
  }
  return -1;
}

std::vector<int> Skeleton::Children(int joint) const {
  std::vector<int> children;
  for (int i = 0; i < num_joints(); ++i) {
    if (joints_[i].parent == joint && i != joint) children.push_back(i);
  }
  return children;
}

std::vector<Rigid3d> Skeleton::WorldFromJoint(const SkeletonPose& pose) const {
  std::vector<Rigid3d> world_from_joint(joints_.size());
  for (int i = 0; i < num_joints(); ++i) {
    const Joint& j = joints_[i];
    const Eigen::Quaterniond local = i < static_cast<int>(pose.local_rotations.size())
                                         ? pose.local_rotations[i].normalized()
                                         : Eigen::Quaterniond::Identity();
    const Rigid3d link = j.parent_from_joint_rest * Rigid3d::FromRotation(local);
    if (j.parent < 0) {
      world_from_joint[i] = Rigid3d::FromTranslation(pose.root_translation) * link;
    } else {
      world_from_joint[i] = world_from_joint[j.parent] * link;
    }
  }
  return world_from_joint;
}

}  // namespace sfsat
