#include "tracker/model/subject_model.h"

#include <chrono>
#include <optional>
#include <sstream>

#include "core/skeleton/body_model.h"
#include "core/util/format_fixed.h"
#include "tracker/model/outer_surface.h"

namespace sfsat {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The proximal joint an elbow or knee turns about ("" for the others).
std::string ProximalRole(const std::string& role) {
  const auto replace = [&](const std::string& from, const std::string& to) {
    return role.substr(0, role.size() - from.size()) + to;
  };
  const auto ends_with = [&](const std::string& suffix) {
    return role.size() >= suffix.size() &&
           role.compare(role.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with("elbow")) return replace("elbow", "shoulder");
  if (ends_with("knee")) return replace("knee", "hip");
  return "";
}

// The model's joints, torso pivot and end sites from the merged skeleton.
Status PlaceJoints(const SkeletonJoints& merged, ArticulatedModel* model) {
  for (ModelJoint& joint : model->joints) {
    const auto it = merged.find(joint.role);
    if (it == merged.end()) return Status::Error("subject model: no " + joint.role + " joint");
    joint.position_in_reference_m = it->second.centre_m;
    if (joint.type == JointType::kHinge) joint.hinge_axis_in_reference = it->second.axis;
  }
  // The torso turns about the middle of the hips.
  model->torso_pivot_in_reference_m =
      0.5 * (merged.at("left_hip").centre_m + merged.at("right_hip").centre_m);
  return Status::Ok();
}

}  // namespace

Status SubjectModelOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(shape.Check().WithContext("shape"));
  SFSAT_RETURN_IF_ERROR(joint.Check().WithContext("joint"));
  SFSAT_RETURN_IF_ERROR(registration.Check().WithContext("registration"));
  SFSAT_RETURN_IF_ERROR(cutting.Check().WithContext("cutting"));
  SFSAT_RETURN_IF_ERROR(end_sites.Check().WithContext("end_sites"));
  return Status::Ok();
}

std::string ExerciseSequenceName(const std::string& role) {
  return role == "spine" ? "calib_waist" : "calib_" + role;
}

std::vector<std::string> SubjectJointRoles(const SubjectModelOptions& options) {
  std::vector<std::string> roles = {"left_shoulder", "right_shoulder", "left_hip",  "right_hip",
                                    "left_elbow",    "right_elbow",    "left_knee", "right_knee"};
  if (options.waist) roles.push_back("spine");
  return roles;
}

JointKind KindOfJointRole(const std::string& role) {
  const bool hinge =
      role.find("elbow") != std::string::npos || role.find("knee") != std::string::npos;
  return hinge ? JointKind::kHinge : JointKind::kBall;
}

StatusOr<SubjectModel> BuildSubjectModel(const SubjectModelInputs& inputs,
                                         const SubjectModelOptions& options,
                                         const SubjectProgress& progress) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("subject model options"));
  if (!inputs.read_exercise) return Status::Error("subject model: no exercise reader");
  const auto log = [&](const std::string& message) {
    if (progress) progress(message);
  };
  const auto start = std::chrono::steady_clock::now();
  SubjectModel out;

  log("body shape from the turntable (" + std::to_string(inputs.turntable.frames.size()) +
      " frames)");
  {
    ShapeProgress shape_progress;
    shape_progress.stage = [&](const std::string& m) { log("shape: " + m); };
    StatusOr<TurntableShape> shape =
        BuildTurntableShape(inputs.turntable, options.shape, shape_progress);
    if (!shape.ok()) return shape.status().WithContext(inputs.turntable_sequence);
    out.shape = std::move(*shape);
  }
  for (const std::string& w : out.shape.warnings) out.warnings.push_back("shape: " + w);
  out.shape_time_s = SecondsSince(start);

  const TurntableFrameImages& t0 = inputs.turntable.frames.front();
  SFSAT_ASSIGN_OR_RETURN(
      const RigidFrame reference,
      PrepareRigidFrame(t0.frame, t0.rig, t0.images_bgr, t0.masks, options.joint.frames));

  const auto joints_start = std::chrono::steady_clock::now();
  // Proximal joints first: the elbows and knees turn about them.
  for (const std::string& role : SubjectJointRoles(options)) {
    const std::string sequence = ExerciseSequenceName(role);
    log(role + ": reading " + sequence);
    StatusOr<TurntableInput> exercise = inputs.read_exercise(role);
    if (!exercise.ok()) return exercise.status().WithContext(role);
    const JointKind kind = KindOfJointRole(role);
    log(role + " (" + JointKindName(kind) + "): articulated SFS over " +
        std::to_string(exercise->frames.size()) + " frames");
    StatusOr<OneJointResult> estimate = EstimateOneJoint(*exercise, kind, options.joint);
    if (!estimate.ok()) return estimate.status().WithContext(role + " (" + sequence + ")");
    const TurntableFrameImages& e0 = exercise->frames.front();
    SFSAT_ASSIGN_OR_RETURN(
        const RigidFrame exercise_frame0,
        PrepareRigidFrame(e0.frame, e0.rig, e0.images_bgr, e0.masks, options.joint.frames));
    std::optional<Eigen::Vector3d> proximal;
    const std::string proximal_role = ProximalRole(role);
    if (!proximal_role.empty()) proximal = out.registered.at(proximal_role).centre_m;
    StatusOr<ExerciseRegistration> registration =
        RegisterExercise(reference, exercise_frame0, *estimate, proximal, options.registration);
    if (!registration.ok()) return registration.status().WithContext(role + " (" + sequence + ")");
    SkeletonJoint joint;
    joint.kind = kind;
    joint.centre_m = registration->centre_m;
    joint.axis = registration->axis;
    out.registered[role] = joint;
    std::string line = role + ": centre (" + FormatFixed(joint.centre_m.x(), 4) + ", " +
                       FormatFixed(joint.centre_m.y(), 4) + ", " +
                       FormatFixed(joint.centre_m.z(), 4) +
                       ") m in the reference frame; body registration " +
                       FormatFixed(registration->body_alignment.cost_per_term, 4) + " per term";
    if (registration->limb_rotated) {
      line += ", straight limb turned " + FormatFixed(registration->limb_rotation_deg, 2) +
              " deg about " + proximal_role;
    }
    log(line);
    out.joints.push_back({role, std::move(*estimate), std::move(*registration)});
  }
  out.joints_time_s = SecondsSince(joints_start);

  const auto merge_start = std::chrono::steady_clock::now();
  SFSAT_ASSIGN_OR_RETURN(out.axes, BodyAxesOf(out.registered));
  out.merged = out.registered;
  if (options.symmetry) {
    SFSAT_ASSIGN_OR_RETURN(out.symmetry, ApplySymmetryRules(out.axes, &out.merged));
    log("symmetry: shoulder heights differed by " +
        FormatFixed(out.symmetry.shoulder_height_mm, 1) + " mm, hips " +
        FormatFixed(out.symmetry.hip_height_mm, 1) + " mm, upper arms " +
        FormatFixed(out.symmetry.upper_arm_length_mm, 1) + " mm, thighs " +
        FormatFixed(out.symmetry.thigh_length_mm, 1) + " mm");
  }
  OrientHingeAxes(out.axes, &out.merged);

  // The model's points: every voxel of the refined hull's outer surface
  // (outer_surface.h: not the walls of cavities that silhouette holes carve), so
  // that the surface stays closed (the tracker's collision solids flood its
  // outside). The few no view colored (armpits, soles) keep their grey; no view
  // sees them at run time either.
  const ShapeSurface& surface = out.shape.surface;
  const std::vector<uint8_t> outer = OuterSurfaceVoxels(out.shape.hull);
  std::vector<Eigen::Vector3d> positions;
  std::vector<size_t> kept;
  for (size_t i = 0; i < surface.positions_m.size(); ++i) {
    if (i < outer.size() && !outer[i]) continue;
    positions.push_back(surface.positions_m[i]);
    kept.push_back(i);
  }
  if (positions.size() < surface.positions_m.size()) {
    log("left out " + std::to_string(surface.positions_m.size() - positions.size()) +
        " surface voxels on the walls of cavities inside the hull");
  }
  SFSAT_ASSIGN_OR_RETURN(out.cutting, CutIntoParts(out.shape.hull.grid, positions, out.merged,
                                                   out.axes, options.cutting));
  log("cut " + std::to_string(positions.size()) + " surface points into parts (arm planes at " +
      FormatFixed(out.cutting.left_arm.angle_deg, 0) + " and " +
      FormatFixed(out.cutting.right_arm.angle_deg, 0) + " deg)");

  if (options.waist)
    SplitTrunkAtSpine(positions, out.merged.at("spine").centre_m, out.axes, &out.cutting);

  ArticulatedModel& model = out.model;
  model = options.waist ? TrunkSegmentBodyModelStructure({"spine"}) : DefaultBodyModelStructure();
  SFSAT_RETURN_IF_ERROR(PlaceJoints(out.merged, &model));
  SFSAT_ASSIGN_OR_RETURN(model.end_sites,
                         EstimateEndSites(positions, out.cutting.part_ids, out.merged, out.axes,
                                          options.end_sites, &out.warnings));
  // The head rides on the trunk segment.
  for (ModelEndSite& site : model.end_sites) {
    if (options.waist && site.role == "head") site.part_id = kFirstTrunkSegmentPartId;
  }
  model.points.reserve(positions.size());
  for (size_t k = 0; k < positions.size(); ++k) {
    ModelPoint point;
    point.position_in_reference_m = positions[k];
    point.color_rgb = surface.colors_rgb[kept[k]].cast<double>().cwiseMax(0.0).cwiseMin(1.0);
    point.part_id = out.cutting.part_ids[k];
    model.points.push_back(point);
  }
  model.reference_cameras = t0.rig;
  model.reference_images = t0.images_bgr;
  model.reference_masks = t0.masks;
  model.provenance = {
      {"builder", "sfs"}, {"sequence", inputs.turntable_sequence}, {"frame", t0.frame}};
  SFSAT_RETURN_IF_ERROR(model.Validate().WithContext("subject model"));
  out.merge_time_s = SecondsSince(merge_start);
  out.total_time_s = SecondsSince(start);
  return out;
}

}  // namespace sfsat
