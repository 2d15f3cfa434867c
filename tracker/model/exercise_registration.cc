#include "tracker/model/exercise_registration.h"

#include <chrono>
#include <cmath>
#include <string>

namespace sfsat {
namespace {

// Whether x lies along the bone from a to b: it projects onto the segment beyond
// a (not behind the proximal joint, where the body is) and lies within radius of
// the bone's line.
bool AlongBone(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
               double radius) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (!(length2 > 0)) return false;
  const double s = (x - a).dot(ab) / length2;
  return s > 0 && s <= 1 && (x - (a + s * ab)).norm() < radius;
}

double RotationDeg(const Eigen::Quaterniond& q) {
  return Eigen::AngleAxisd(q.normalized()).angle() * 180.0 / M_PI;
}

}  // namespace

Status ExerciseRegistrationOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(body_alignment.Check().WithContext("body_alignment"));
  SFSAT_RETURN_IF_ERROR(limb_alignment.Check().WithContext("limb_alignment"));
  if (!(limb_radius_m > 0 && limb_radius_m <= 0.5)) {
    return Status::Error("limb_radius_m: expected a distance in (0, 0.5] m");
  }
  if (min_points < 10) return Status::Error("min_points: expected >= 10");
  return Status::Ok();
}

StatusOr<ExerciseRegistration> RegisterExercise(
    const RigidFrame& reference, const RigidFrame& exercise_frame0, const OneJointResult& joint,
    const std::optional<Eigen::Vector3d>& proximal_joint_in_reference,
    const ExerciseRegistrationOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("exercise registration options"));
  const auto start = std::chrono::steady_clock::now();
  if (joint.moving.size() != joint.reference_points.size()) {
    return Status::Error("exercise registration: the joint's labels do not match its points");
  }
  // Split the exercise's frame-0 points: the still body and the exercised limb.
  // The exercise's frame 0 and the model's reference frame hold the subject at
  // about the same place, so the proximal joint of the reference frame picks the
  // proximal bone's points before the registration is known.
  std::vector<ColoredSurfacePoint> body_points, limb_points;
  for (size_t i = 0; i < joint.reference_points.size(); ++i) {
    const ColoredSurfacePoint& p = joint.reference_points[i];
    bool limb = joint.moving[i] != 0;
    if (!limb && proximal_joint_in_reference) {
      limb = AlongBone(p.position_in_world, *proximal_joint_in_reference, joint.joint.centre_m,
                       options.limb_radius_m);
    }
    (limb ? limb_points : body_points).push_back(p);
  }
  ExerciseRegistration out;
  out.num_body_points = static_cast<int>(body_points.size());
  if (out.num_body_points < options.min_points) {
    return Status::Error("exercise registration: " + std::to_string(out.num_body_points) +
                         " points of the still body, fewer than " +
                         std::to_string(options.min_points));
  }
  RigidAlignmentFrame exercise = exercise_frame0.AlignmentFrame();
  exercise.csps = &body_points;
  const RigidAlignmentFrame model_frame = reference.AlignmentFrame();
  // Start at the identity: the subject stands where it stood for the turntable.
  // When the hulls' centroids differ by more than a body's thickness, start from
  // their offset instead.
  Rigid3d reference_from_exercise;
  const Eigen::Vector3d offset = reference.hull_centroid_m - exercise_frame0.hull_centroid_m;
  if (offset.norm() > 0.1) reference_from_exercise.translation = offset;
  StatusOr<RigidAlignmentSummary> body =
      AlignRigid(exercise, model_frame, options.body_alignment, &reference_from_exercise);
  if (!body.ok()) return body.status().WithContext("exercise registration: body");
  out.reference_from_exercise = reference_from_exercise;
  out.body_alignment = SummarizeAlignment(*body, options.body_alignment);
  out.reference_from_exercise_joint = reference_from_exercise;

  if (proximal_joint_in_reference) {
    out.num_limb_points = static_cast<int>(limb_points.size());
    if (out.num_limb_points < options.min_points) {
      return Status::Error("exercise registration: " + std::to_string(out.num_limb_points) +
                           " points on the straight limb, fewer than " +
                           std::to_string(options.min_points));
    }
    const Eigen::Vector3d pivot = reference_from_exercise.Inverse() * *proximal_joint_in_reference;
    RigidAlignmentFrame limb = exercise_frame0.AlignmentFrame();
    limb.csps = &limb_points;
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    StatusOr<RigidAlignmentSummary> turned = AlignRigidAboutPoint(
        limb, model_frame, options.limb_alignment, reference_from_exercise, pivot, &rotation);
    if (!turned.ok()) return turned.status().WithContext("exercise registration: straight limb");
    out.limb_rotated = true;
    out.limb_rotation = rotation;
    out.limb_rotation_deg = RotationDeg(rotation);
    out.limb_alignment = SummarizeAlignment(*turned, options.limb_alignment);
    const Rigid3d about_pivot(rotation, pivot - rotation * pivot);
    out.reference_from_exercise_joint = reference_from_exercise * about_pivot;
  }
  out.centre_m = out.reference_from_exercise_joint * joint.joint.centre_m;
  out.axis = (out.reference_from_exercise_joint.rotation * joint.joint.axis).normalized();
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace sfsat
