#include "tracker/model/subject_model_output.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/geometry/rotation.h"
#include "core/io/json_fields.h"
#include "core/io/option_fields.h"
#include "core/io/text_file.h"
#include "core/model/articulated_model_io.h"
#include "core/skeleton/body_model.h"
#include "tracker/model/joint_output.h"
#include "tracker/model/model_picture.h"
#include "tracker/model/shape_output.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json MotionJson(const Rigid3d& m) {
  return {{"aa_rad", Vector(AngleAxisFromQuaternion(m.rotation))}, {"t_m", Vector(m.translation)}};
}

nlohmann::json AlignmentJson(const ReferenceAlignmentSummary& s) {
  return {{"initial_cost", s.initial_cost},
          {"final_cost", s.final_cost},
          {"cost_per_term", s.cost_per_term},
          {"outer_iterations", s.num_outer_iterations},
          {"lm_iterations", s.num_lm_iterations},
          {"forward_visible", s.num_forward_visible},
          {"converged", s.converged},
          {"time_s", s.time_s}};
}

nlohmann::json JointJson(const SkeletonJoint& j) {
  nlohmann::json out = {{"kind", JointKindName(j.kind)}, {"centre_m", Vector(j.centre_m)}};
  if (j.kind == JointKind::kHinge) out["axis"] = Vector(j.axis);
  return out;
}

}  // namespace

nlohmann::json ModelingJson(const SubjectModel& subject, const SubjectOutputInfo& info) {
  nlohmann::json joints = nlohmann::json::array();
  for (const SubjectJoint& j : subject.joints) {
    const ExerciseRegistration& r = j.registration;
    nlohmann::json registration = {
        {"reference_from_exercise", MotionJson(r.reference_from_exercise)},
        {"body_alignment", AlignmentJson(r.body_alignment)},
        {"body_points", r.num_body_points},
        {"time_s", r.time_s}};
    if (r.limb_rotated) {
      registration["limb_rotation_aa_rad"] = Vector(AngleAxisFromQuaternion(r.limb_rotation));
      registration["limb_rotation_deg"] = r.limb_rotation_deg;
      registration["limb_alignment"] = AlignmentJson(r.limb_alignment);
      registration["limb_points"] = r.num_limb_points;
    }
    registration["reference_from_exercise_joint"] = MotionJson(r.reference_from_exercise_joint);
    const JointConditioning& c = j.estimate.joint.conditioning;
    joints.push_back({{"role", j.role},
                      {"sequence", ExerciseSequenceName(j.role)},
                      {"in_exercise",
                       {{"centre_m", Vector(j.estimate.joint.centre_m)},
                        {"axis", Vector(j.estimate.joint.axis)},
                        {"residual_rms_mm", j.estimate.joint.residual_rms_mm}}},
                      {"conditioning",
                       {{"range_deg", c.range_deg},
                        {"rank", c.rank},
                        {"singular_values", Vector(c.singular_values)},
                        {"num_frames", c.num_frames},
                        {"dropped", c.dropped.size()}}},
                      {"registration", registration},
                      {"registered", JointJson(subject.registered.at(j.role))},
                      {"merged", JointJson(subject.merged.at(j.role))},
                      {"time_s", j.estimate.total_time_s}});
  }
  const SymmetryResiduals& s = subject.symmetry;
  const PartCutting& cut = subject.cutting;
  nlohmann::json points_per_part = nlohmann::json::object();
  for (int p = 0; p < kNumBodyParts && p < static_cast<int>(cut.points_per_part.size()); ++p) {
    points_per_part[PartTable()[p].name] = cut.points_per_part[p];
  }
  if (cut.points_per_part.size() > static_cast<size_t>(kNumBodyParts) &&
      cut.points_per_part[kNumBodyParts] > 0) {
    points_per_part[TrunkSegmentPartName("spine")] = cut.points_per_part[kNumBodyParts];
  }
  const auto arm = [](const ArmCut& a) {
    return nlohmann::json{
        {"angle_deg", a.angle_deg}, {"normal", Vector(a.normal)}, {"voxels_cut", a.voxels_cut}};
  };
  return {{"format", kModelingFormatName},
          {"version", kModelingFormatVersion},
          {"subject", info.subject_dir},
          {"joints", joints},
          {"body_axes",
           {{"up", Vector(subject.axes.up)},
            {"left", Vector(subject.axes.left)},
            {"forward", Vector(subject.axes.forward)}}},
          {"symmetry_residuals",
           {{"shoulder_height_mm", s.shoulder_height_mm},
            {"hip_height_mm", s.hip_height_mm},
            {"upper_arm_length_mm", s.upper_arm_length_mm},
            {"thigh_length_mm", s.thigh_length_mm},
            {"upper_arm_length_m", s.upper_arm_length_m},
            {"thigh_length_m", s.thigh_length_m}}},
          {"cutting",
           {{"left_arm", arm(cut.left_arm)},
            {"right_arm", arm(cut.right_arm)},
            {"left_leg_normal", Vector(cut.left_leg_normal)},
            {"right_leg_normal", Vector(cut.right_leg_normal)},
            {"points_per_part", points_per_part}}},
          {"num_points", subject.model.points.size()},
          {"timing",
           {{"shape_s", subject.shape_time_s},
            {"joints_s", subject.joints_time_s},
            {"merge_s", subject.merge_time_s},
            {"total_s", subject.total_time_s}}},
          {"warnings", subject.warnings},
          {"provenance", info.provenance}};
}

Status WriteSubjectModel(const std::string& dir, const SubjectModel& subject,
                         const SubjectModelOptions& options, const SubjectOutputInfo& info) {
  const fs::path modeling = fs::path(dir) / "modeling";
  std::error_code ec;
  fs::create_directories(modeling / "joints", ec);
  if (ec) return Status::Error(modeling.string() + ": cannot create directory: " + ec.message());
  ShapeOutputOptions shape;
  shape.binary_ply = info.binary_ply;
  shape.sequence = subject.model.provenance.value("sequence", "");
  shape.provenance = info.provenance;
  SFSAT_RETURN_IF_ERROR(
      WriteTurntableShape((modeling / "shape").string(), subject.shape, options.shape, shape));
  for (const SubjectJoint& j : subject.joints) {
    JointOutputInfo joint;
    joint.joint = j.role;
    joint.sequence = (fs::path(info.subject_dir) / ExerciseSequenceName(j.role)).string();
    joint.binary_ply = info.binary_ply;
    joint.provenance = info.provenance;
    SFSAT_RETURN_IF_ERROR(
        WriteOneJoint((modeling / "joints" / j.role).string(), j.estimate, options.joint, joint));
  }
  const std::string picture_path = (modeling / "model.png").string();
  if (!cv::imwrite(picture_path, ModelPicture(subject.model))) {
    return Status::Error(picture_path + ": cannot write");
  }
  const nlohmann::json config = {{"format", kModelingFormatName},
                                 {"version", kModelingFormatVersion},
                                 {"subject", info.subject_dir},
                                 {"options", OptionsToJson(options)},
                                 {"provenance", info.provenance}};
  SFSAT_RETURN_IF_ERROR(
      WriteTextFile((modeling / "config.json").string(), JsonText(config) + "\n"));
  SFSAT_RETURN_IF_ERROR(WriteTextFile((modeling / "modeling.json").string(),
                                      JsonText(ModelingJson(subject, info)) + "\n"));
  // The model last: its completion marker then lists modeling/ too.
  return WriteArticulatedModel(dir, subject.model);
}

}  // namespace sfsat
