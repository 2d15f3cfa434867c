#include "tracker/model/skeleton_merge.h"

#include <Eigen/Geometry>
#include <cmath>

namespace sfsat {
namespace {

StatusOr<const SkeletonJoint*> Find(const SkeletonJoints& joints, const std::string& role) {
  const auto it = joints.find(role);
  if (it == joints.end()) return Status::Error("skeleton: no " + role + " joint");
  return &it->second;
}

// Equal heights of a left / right pair; returns left minus right before (m).
double EqualHeights(const Eigen::Vector3d& up, SkeletonJoint* left, SkeletonJoint* right) {
  const double hl = left->centre_m.dot(up), hr = right->centre_m.dot(up);
  const double mean = 0.5 * (hl + hr);
  left->centre_m += (mean - hl) * up;
  right->centre_m += (mean - hr) * up;
  return hl - hr;
}

// Equal bone lengths of a left / right pair (proximal -> distal joint); the
// distal joints move along their bones. Returns left minus right before (m) and
// the mean in *length.
StatusOr<double> EqualLengths(const SkeletonJoint& left_proximal, SkeletonJoint* left_distal,
                              const SkeletonJoint& right_proximal, SkeletonJoint* right_distal,
                              const std::string& bone, double* length) {
  const Eigen::Vector3d dl = left_distal->centre_m - left_proximal.centre_m;
  const Eigen::Vector3d dr = right_distal->centre_m - right_proximal.centre_m;
  if (dl.norm() < 1e-3 || dr.norm() < 1e-3) {
    return Status::Error("skeleton: a " + bone + " has zero length (its two joints coincide)");
  }
  *length = 0.5 * (dl.norm() + dr.norm());
  left_distal->centre_m = left_proximal.centre_m + *length * dl.normalized();
  right_distal->centre_m = right_proximal.centre_m + *length * dr.normalized();
  return dl.norm() - dr.norm();
}

}  // namespace

const std::vector<std::string>& LimbJointRoles() {
  static const std::vector<std::string> roles = {"left_shoulder", "left_elbow", "right_shoulder",
                                                 "right_elbow",   "left_hip",   "left_knee",
                                                 "right_hip",     "right_knee"};
  return roles;
}

StatusOr<BodyAxes> BodyAxesOf(const SkeletonJoints& joints) {
  for (const std::string& role : LimbJointRoles()) {
    SFSAT_RETURN_IF_ERROR(Find(joints, role).status());
  }
  BodyAxes axes;
  const Eigen::Vector3d across = joints.at("left_shoulder").centre_m -
                                 joints.at("right_shoulder").centre_m +
                                 joints.at("left_hip").centre_m - joints.at("right_hip").centre_m;
  Eigen::Vector3d left = across - across.dot(axes.up) * axes.up;
  if (left.norm() < 0.05) {
    return Status::Error(
        "skeleton: the left and right shoulders and hips do not give a left direction (they lie "
        "on top of each other)");
  }
  axes.left = left.normalized();
  axes.forward = axes.left.cross(axes.up).normalized();
  return axes;
}

StatusOr<SymmetryResiduals> ApplySymmetryRules(const BodyAxes& axes, SkeletonJoints* joints) {
  for (const std::string& role : LimbJointRoles()) {
    SFSAT_RETURN_IF_ERROR(Find(*joints, role).status());
  }
  SkeletonJoints& j = *joints;
  SymmetryResiduals r;
  r.shoulder_height_mm = 1e3 * EqualHeights(axes.up, &j["left_shoulder"], &j["right_shoulder"]);
  r.hip_height_mm = 1e3 * EqualHeights(axes.up, &j["left_hip"], &j["right_hip"]);
  SFSAT_ASSIGN_OR_RETURN(const double arm,
                         EqualLengths(j["left_shoulder"], &j["left_elbow"], j["right_shoulder"],
                                      &j["right_elbow"], "upper arm", &r.upper_arm_length_m));
  SFSAT_ASSIGN_OR_RETURN(const double thigh,
                         EqualLengths(j["left_hip"], &j["left_knee"], j["right_hip"],
                                      &j["right_knee"], "thigh", &r.thigh_length_m));
  r.upper_arm_length_mm = 1e3 * arm;
  r.thigh_length_mm = 1e3 * thigh;
  return r;
}

void OrientHingeAxes(const BodyAxes& axes, SkeletonJoints* joints) {
  for (auto& [role, joint] : *joints) {
    if (joint.kind == JointKind::kHinge && joint.axis.dot(axes.left) > 0) joint.axis = -joint.axis;
  }
}

}  // namespace sfsat
