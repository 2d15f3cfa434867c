// Skeleton: a joint tree with rest transforms and canonical roles.
//
// Conventions:
//  - Joints are stored parents-first: joints[i].parent < i, the root has -1.
//  - parent_from_joint_rest is the joint's frame relative to its parent's frame
//    at the rest pose (for the root: world_from_root at rest). World frame: Z up,
//    metres, subject facing +Y, its right side towards +X.
//  - A SkeletonPose gives each joint a local rotation applied in the joint's own
//    rest frame, and the root a translation offset in world coordinates:
//      world_from_joint[root] = T(root_translation) * parent_from_joint_rest[root] * R(local[root])
//      world_from_joint[i]    = world_from_joint[parent] * parent_from_joint_rest[i] * R(local[i])
//    The zero pose (identity rotations, zero translation) is the rest pose.
//  - role is a canonical role name from body_model.h ("left_elbow") or empty.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"

namespace sfsat {

struct Joint {
  std::string name;
  int parent = -1;
  Rigid3d parent_from_joint_rest;
  std::string role;  // canonical role or ""
};

struct SkeletonPose {
  Eigen::Vector3d root_translation = Eigen::Vector3d::Zero();  // metres, world
  std::vector<Eigen::Quaterniond> local_rotations;             // one per joint

  static SkeletonPose Rest(int num_joints) {
    SkeletonPose p;
    p.local_rotations.assign(num_joints, Eigen::Quaterniond::Identity());
    return p;
  }
};

class Skeleton {
 public:
  Skeleton() = default;
  explicit Skeleton(std::vector<Joint> joints) : joints_(std::move(joints)) {}

  // Checks parents-first order, unique names, unique roles and known role names.
  Status Validate() const;

  int num_joints() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  std::vector<Joint>& mutable_joints() { return joints_; }
  const Joint& joint(int i) const { return joints_[i]; }

  int FindJoint(const std::string& name) const;  // -1 when absent
  int FindRole(const std::string& role) const;   // -1 when absent
  std::vector<int> Children(int joint) const;

  // world_from_joint for every joint at the given pose (see conventions above).
  std::vector<Rigid3d> WorldFromJoint(const SkeletonPose& pose) const;
  std::vector<Rigid3d> WorldFromJointRest() const {
    return WorldFromJoint(SkeletonPose::Rest(num_joints()));
  }

 private:
  std::vector<Joint> joints_;
};

}  // namespace sfsat
