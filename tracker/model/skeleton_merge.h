// The joint skeleton of the estimated model and the merge rules of Cheung et al.
// Part II §2.4 (docs/modeling.md "Merge"): the joints of the exercises, all in
// the model's reference frame (exercise_registration.h), made symmetric:
//  - equal heights: the left and right shoulder are set to their mean height
//    along the body's up axis, and so are the hips;
//  - equal lengths: the left and right upper arm (shoulder to elbow) and thigh
//    (hip to knee) take the mean of the two lengths; each elbow or knee moves
//    along its bone.
// What the rules changed (the residuals before the merge) is reported: a large
// one says an exercise went wrong, not that the subject is asymmetric.
//
// The body's axes come from the joints: up is the world's +Z (the studio
// convention: the subject stands on the ground plane); left points from the
// right shoulder and hip to the left ones, in the horizontal plane; forward is
// left x up.
//
// Units: metres in, millimetres in the residuals.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/util/status.h"
#include "tracker/model/joint_from_motions.h"

namespace sfsat {

struct SkeletonJoint {
  JointKind kind = JointKind::kBall;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // hinges: unit
};

// Joints by role ("left_shoulder", ..., "right_knee", optionally "spine").
using SkeletonJoints = std::map<std::string, SkeletonJoint>;

// The eight limb joints the merge and the model need, in model order.
const std::vector<std::string>& LimbJointRoles();

struct BodyAxes {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d left = -Eigen::Vector3d::UnitX();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitY();
};

// Fails when a limb joint is missing or the shoulders and hips do not give a
// left direction (left and right joints on top of each other).
StatusOr<BodyAxes> BodyAxesOf(const SkeletonJoints& joints);

struct SymmetryResiduals {
  // Left minus right, before the merge.
  double shoulder_height_mm = 0;
  double hip_height_mm = 0;
  double upper_arm_length_mm = 0;
  double thigh_length_mm = 0;
  // The merged lengths.
  double upper_arm_length_m = 0;
  double thigh_length_m = 0;
};

// Applies both rules in place (heights first, then lengths).
StatusOr<SymmetryResiduals> ApplySymmetryRules(const BodyAxes& axes, SkeletonJoints* joints);

// Orients every hinge axis towards the subject's right (axis . left < 0), the
// convention of the oracle model: a hinge angle then means the same on either
// side and on any subject.
void OrientHingeAxes(const BodyAxes& axes, SkeletonJoints* joints);

}  // namespace sfsat
