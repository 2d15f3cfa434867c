// Registration of a one-joint exercise into the turntable's reference frame
// (Cheung et al. Part II §2.2.2, Figs. 2-3; docs/modeling.md "Registration"):
// the joint estimated in the exercise's own reference frame (its frame 0, world
// coordinates of that frame) is carried into the model's reference frame (the
// turntable's frame 0).
//
//  1. Body (6 DOF, §2.2.2 B): the exercise's frame-0 CSPs of the still body are
//     aligned rigidly onto the turntable reference frame's silhouettes and
//     colors (AlignRigid, forward term: the turntable frame holds the limb the
//     exercise moves and more, so only the exercise's points move). The points
//     of the exercised limb are left out: the moving part, and for an elbow or
//     knee exercise also the base points near the proximal bone (the upper arm
//     or thigh, which the knee exercise holds flexed).
//  2. Straight limb (3 DOF, §2.2.2 A and B): for an elbow or knee exercise, the
//     straight limb of its frame 0 (the moving part and the proximal bone's
//     points) turns about the shoulder or hip, already in the reference frame
//     from its own exercise, onto the turntable frame (AlignRigidAboutPoint).
//     This is the limb joint alignment through the straight-limb frame: the
//     elbow or knee then sits on the upper arm or thigh of the turntable pose.
//
// Reads only images, masks and calibration (never gt/). World metres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"
#include "tracker/align/rigid_alignment.h"
#include "tracker/model/joint_from_motions.h"
#include "tracker/model/one_joint_sfs.h"
#include "tracker/model/reference_frame_alignment.h"
#include "tracker/model/rigid_frame.h"

namespace sfsat {

struct ExerciseRegistrationOptions {
  // The body's and the straight limb's alignments (forward term only: see the
  // header).
  RigidAlignmentOptions body_alignment = ForwardOnly();
  RigidAlignmentOptions limb_alignment = ForwardOnly();
  // Elbow and knee exercises: base points within this distance of the bone
  // from the proximal joint to the exercise's joint, and projecting onto it
  // beyond the proximal joint, are the proximal bone's (an upper arm or thigh is
  // at most about 8 cm thick).
  double limb_radius_m = 0.12;
  // Fewer body or limb points than this is an error: the alignment would be
  // unconstrained.
  int min_points = 30;

  Status Check() const;

  static RigidAlignmentOptions ForwardOnly() {
    RigidAlignmentOptions a;
    a.use_backward = false;
    return a;
  }

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = ExerciseRegistrationOptions;
    v.Group("body_alignment", &O::body_alignment);
    v.Group("limb_alignment", &O::limb_alignment);
    v.Field("limb_radius_m", &O::limb_radius_m, "m",
            "elbow and knee exercises: base points this close to the proximal bone are the "
            "limb's");
    v.Field("min_points", &O::min_points, "", "fewer body or limb points is an error");
  }
};

struct ExerciseRegistration {
  // Exercise frame-0 world -> model reference frame, of the still body.
  Rigid3d reference_from_exercise;
  ReferenceAlignmentSummary body_alignment;
  int num_body_points = 0;
  // Elbow and knee exercises: the straight limb's rotation about the proximal
  // joint (exercise axes) and the motion that carries the joint:
  // reference_from_exercise * T(p) R T(-p).
  bool limb_rotated = false;
  Eigen::Quaterniond limb_rotation = Eigen::Quaterniond::Identity();
  double limb_rotation_deg = 0;
  ReferenceAlignmentSummary limb_alignment;
  int num_limb_points = 0;
  Rigid3d reference_from_exercise_joint;
  // The joint in the model's reference frame.
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // hinges
  double time_s = 0;
};

// Registers one exercise. reference: the turntable's prepared frame 0;
// exercise_frame0: the exercise's prepared frame 0 (its points need not be
// those of `joint`); joint: the exercise's one-joint result (reference_points
// are frame-0 CSPs with their labels); proximal_joint_in_reference: for an elbow
// or knee exercise, the shoulder or hip already in the model's reference frame
// (nullopt for the others).
StatusOr<ExerciseRegistration> RegisterExercise(
    const RigidFrame& reference, const RigidFrame& exercise_frame0, const OneJointResult& joint,
    const std::optional<Eigen::Vector3d>& proximal_joint_in_reference,
    const ExerciseRegistrationOptions& options);

}  // namespace sfsat
