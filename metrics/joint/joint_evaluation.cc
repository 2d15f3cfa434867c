#include "metrics/joint/joint_evaluation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/geometry/rotation.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/ply.h"
#include "core/io/text_file.h"
#include "core/skeleton/body_model.h"
#include "metrics/report/metrics_json.h"

namespace sfsat {
namespace {

StatusOr<Eigen::Vector3d> ReadVector(const nlohmann::json& j, const std::string& key,
                                     const std::string& where) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) {
    return Status::Error(where + ": " + key + ": expected an array of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[key][i].is_number()) {
      return Status::Error(where + ": " + key + ": expected an array of 3 numbers");
    }
    v[i] = j[key][i].get<double>();
    if (!std::isfinite(v[i])) return Status::Error(where + ": " + key + ": not finite");
  }
  return v;
}

StatusOr<Rigid3d> ReadMotion(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) return Status::Error(where + ": expected an object");
  SFSAT_ASSIGN_OR_RETURN(const Eigen::Vector3d aa, ReadVector(j, "aa_rad", where));
  SFSAT_ASSIGN_OR_RETURN(const Eigen::Vector3d t, ReadVector(j, "t_m", where));
  return Rigid3d(QuaternionFromAngleAxis(aa), t);
}

// The part whose root joint has the role, and every part below it.
std::vector<bool> MovingParts(const std::string& role, BodyPart* child) {
  std::vector<bool> moving(kNumBodyParts + 1, false);
  *child = BodyPart::kBackground;
  for (const PartInfo& p : PartTable()) {
    if (role == p.root_role) *child = p.part;
  }
  if (*child == BodyPart::kBackground) return moving;
  moving[static_cast<int>(*child)] = true;
  for (bool changed = true; changed;) {
    changed = false;
    for (const PartInfo& p : PartTable()) {
      const int id = static_cast<int>(p.part), parent = static_cast<int>(p.parent);
      if (!moving[id] && parent > 0 && moving[parent]) moving[id] = changed = true;
    }
  }
  return moving;
}

double Rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

StatusOr<JointDirectory> ReadJointDirectory(const std::string& dir) {
  JointDirectory d;
  d.dir = dir;
  const std::string path = dir + "/joint.json";
  SFSAT_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  SFSAT_RETURN_IF_ERROR(CheckCompleteOutput(dir, "joint"));
  SFSAT_ASSIGN_OR_RETURN(d.json, ParseJsonText(text, path));
  if (!d.json.is_object()) {
    return Status::Error(path + ": not a JSON object");
  }
  if (d.json.value("format", std::string()) != "sfsat-one-joint") {
    return Status::Error(path + ": format: expected \"sfsat-one-joint\"");
  }
  if (!d.json.contains("joint") || !d.json["joint"].is_string()) {
    return Status::Error(path + ": joint: expected a string");
  }
  d.joint = d.json["joint"].get<std::string>();
  d.kind = d.json.value("kind", std::string());
  if (d.kind != "ball" && d.kind != "hinge") {
    return Status::Error(path + ": kind: expected \"ball\" or \"hinge\"");
  }
  SFSAT_ASSIGN_OR_RETURN(d.centre_m, ReadVector(d.json, "centre_m", path));
  SFSAT_ASSIGN_OR_RETURN(d.axis, ReadVector(d.json, "axis", path));
  const nlohmann::json& c = d.json.value("conditioning", nlohmann::json::object());
  d.range_deg = c.value("range_deg", 0.0);
  if (c.contains("dropped_frames") && c["dropped_frames"].is_array()) {
    for (const nlohmann::json& f : c["dropped_frames"]) {
      if (f.is_number_integer()) d.dropped_frames.push_back(f.get<int>());
    }
  }
  if (!d.json.contains("frames") || !d.json["frames"].is_array() || d.json["frames"].empty()) {
    return Status::Error(path + ": frames: expected a non-empty array");
  }
  for (size_t i = 0; i < d.json["frames"].size(); ++i) {
    const nlohmann::json& f = d.json["frames"][i];
    const std::string where = path + ": frames[" + std::to_string(i) + "]";
    if (!f.is_object() || !f.contains("frame") || !f["frame"].is_number_integer() ||
        f["frame"].get<int>() < 0) {
      return Status::Error(where + ": frame: expected an integer >= 0");
    }
    JointDirectoryFrame frame;
    frame.frame = f["frame"].get<int>();
    SFSAT_ASSIGN_OR_RETURN(frame.base_from_reference,
                           ReadMotion(f.value("base_from_reference", nlohmann::json()),
                                      where + ".base_from_reference"));
    SFSAT_ASSIGN_OR_RETURN(frame.limb_from_reference,
                           ReadMotion(f.value("limb_from_reference", nlohmann::json()),
                                      where + ".limb_from_reference"));
    d.frames.push_back(frame);
  }
  SFSAT_ASSIGN_OR_RETURN(const PlyMesh cloud, ReadPly(dir + "/csps_segmented.ply"));
  if (cloud.labels.size() != cloud.positions.size()) {
    return Status::Error(dir + "/csps_segmented.ply: expected a part label per vertex");
  }
  for (size_t i = 0; i < cloud.positions.size(); ++i) {
    d.points_m.push_back(cloud.positions[i].cast<double>());
    d.moving.push_back(cloud.labels[i] != 0);
  }
  return d;
}

StatusOr<JointEvaluation> EvaluateJoint(const JointDirectory& d, const GroundTruth& gt,
                                        const TriangleMesh& mesh,
                                        const JointEvaluationOptions& options) {
  JointEvaluation e;
  const int joint = gt.skeleton.FindRole(d.joint);
  if (joint < 0) return Status::Error("gt/skeleton.json: no joint has the role " + d.joint);
  BodyPart child = BodyPart::kBackground;
  const std::vector<bool> moving_part = MovingParts(d.joint, &child);
  // A torso joint (the spine of the waist exercise) splits the torso part: its
  // moving side's truth is the joint's own motion, and the mesh's part labels do
  // not tell the two sides apart.
  const bool torso_joint = child == BodyPart::kBackground;
  std::vector<Rigid3d> role_motions;
  if (torso_joint) {
    SFSAT_ASSIGN_OR_RETURN(role_motions, JointRoleMotions(gt, d.joint));
  }
  const int reference = d.frames.front().frame;
  for (const JointDirectoryFrame& f : d.frames) {
    if (f.frame >= static_cast<int>(gt.frames.size())) {
      return Status::Error(d.dir + "/joint.json: frame " + std::to_string(f.frame) +
                           " is not in gt/ (" + std::to_string(gt.frames.size()) + " frames)");
    }
  }
  const GroundTruthFrame& ref = gt.frames[reference];
  e.true_centre_m = ref.world_from_joint[joint].translation;
  e.centre_error_m = d.centre_m - e.true_centre_m;
  e.centre_error_mm = 1e3 * e.centre_error_m.norm();
  e.hinge = d.kind == "hinge";
  e.num_frames = static_cast<int>(d.frames.size());
  const int child_index = torso_joint ? -1 : static_cast<int>(child) - 1;
  const int parent_index = torso_joint ? 0 : static_cast<int>(GetPartInfo(child).parent) - 1;
  // Motions from the reference frame: P_j P_ref^-1.
  const auto limb_motion = [&](int frame) {
    return torso_joint
               ? role_motions[frame] * role_motions[reference].Inverse()
               : gt.frames[frame].part_motion[child_index] * ref.part_motion[child_index].Inverse();
  };
  double largest = -1;
  std::vector<double> rotation_errors, translation_errors;
  for (const JointDirectoryFrame& f : d.frames) {
    const GroundTruthFrame& g = gt.frames[f.frame];
    const Rigid3d parent = g.part_motion[parent_index] * ref.part_motion[parent_index].Inverse();
    const Rigid3d limb = limb_motion(f.frame);
    const Rigid3d relative = parent.Inverse() * limb;
    const Eigen::AngleAxisd turn(relative.rotation.normalized());
    const double angle = RadToDeg(std::abs(turn.angle()));
    if (angle > largest) {
      largest = angle;
      e.true_axis = turn.angle() >= 0 ? turn.axis() : Eigen::Vector3d(-turn.axis());
    }
    const Rigid3d torso = g.part_motion[0] * ref.part_motion[0].Inverse();
    rotation_errors.push_back(
        RadToDeg(GeodesicAngleRad(f.base_from_reference.rotation, torso.rotation)));
    translation_errors.push_back(
        1e3 * (f.base_from_reference * e.true_centre_m - torso * e.true_centre_m).norm());
  }
  e.true_range_deg = largest;
  if (e.hinge) {
    const double c = std::clamp(std::abs(d.axis.normalized().dot(e.true_axis)), 0.0, 1.0);
    e.axis_error_deg = RadToDeg(std::acos(c));
  }
  e.base_rotation_rms_deg = Rms(rotation_errors);
  e.base_rotation_max_deg = *std::max_element(rotation_errors.begin(), rotation_errors.end());
  e.base_translation_rms_mm = Rms(translation_errors);
  e.base_translation_max_mm =
      *std::max_element(translation_errors.begin(), translation_errors.end());
  e.segmentation_scored = !torso_joint;
  if (torso_joint) return e;
  if (!mesh.has_part_labels() || mesh.positions_m.empty()) {
    return Status::Error("the reference mesh has no part labels: the segmentation is not scored");
  }
  int correct = 0, correct_far = 0, correct_near = 0;
  for (size_t i = 0; i < d.points_m.size(); ++i) {
    const Eigen::Vector3d& p = d.points_m[i];
    size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (size_t v = 0; v < mesh.positions_m.size(); ++v) {
      const double d2 = (mesh.positions_m[v] - p).squaredNorm();
      if (d2 < best) {
        best = d2;
        nearest = v;
      }
    }
    const int label = mesh.part_labels[nearest];
    const bool truly_moving = label > 0 && label <= kNumBodyParts && moving_part[label];
    const bool ok = truly_moving == (d.moving[i] != 0);
    correct += ok;
    if ((p - e.true_centre_m).norm() <= options.near_joint_m) {
      ++e.num_points_near;
      correct_near += ok;
    } else {
      ++e.num_points_far;
      correct_far += ok;
    }
  }
  const auto fraction = [](int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; };
  e.points_on_true_part = fraction(correct, static_cast<int>(d.points_m.size()));
  e.points_on_true_part_far = fraction(correct_far, e.num_points_far);
  e.points_on_true_part_near = fraction(correct_near, e.num_points_near);
  return e;
}

nlohmann::json JointEvaluationToJson(const JointEvaluation& e, const JointDirectory& d) {
  const auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  nlohmann::json j = {{"joint", d.joint},
                      {"kind", d.kind},
                      {"centre_m", vec(d.centre_m)},
                      {"true_centre_m", vec(e.true_centre_m)},
                      {"centre_error_mm", e.centre_error_mm},
                      {"centre_error_m", vec(e.centre_error_m)},
                      {"range_deg", d.range_deg},
                      {"true_range_deg", e.true_range_deg},
                      {"num_frames", e.num_frames},
                      {"dropped_frames", d.dropped_frames},
                      {"base_motion",
                       {{"rotation_rms_deg", e.base_rotation_rms_deg},
                        {"rotation_max_deg", e.base_rotation_max_deg},
                        {"translation_rms_mm", e.base_translation_rms_mm},
                        {"translation_max_mm", e.base_translation_max_mm}}},
                      {"segmentation", nullptr}};
  if (e.segmentation_scored) {
    j["segmentation"] = {{"on_true_part", e.points_on_true_part},
                         {"on_true_part_far", e.points_on_true_part_far},
                         {"on_true_part_near", e.points_on_true_part_near},
                         {"num_points_far", e.num_points_far},
                         {"num_points_near", e.num_points_near}};
  }
  if (e.hinge) {
    j["axis"] = vec(d.axis);
    j["true_axis"] = vec(e.true_axis);
    j["axis_error_deg"] = e.axis_error_deg;
  }
  return j;
}

std::string JointEvaluationTable(const JointEvaluation& e, const JointDirectory& d,
                                 const std::string& title) {
  std::vector<MetricRow> rows = {{"joint", d.joint + " (" + d.kind + ")", ""},
                                 {"centre error", FormatFixed(e.centre_error_mm, 1), "mm"},
                                 {"centre error x / y / z",
                                  FormatFixed(1e3 * e.centre_error_m.x(), 1) + " / " +
                                      FormatFixed(1e3 * e.centre_error_m.y(), 1) + " / " +
                                      FormatFixed(1e3 * e.centre_error_m.z(), 1),
                                  "mm"}};
  if (e.hinge) rows.push_back({"axis error", FormatFixed(e.axis_error_deg, 2), "deg"});
  rows.push_back({"range of motion (true)",
                  FormatFixed(d.range_deg, 1) + " (" + FormatFixed(e.true_range_deg, 1) + ")",
                  "deg"});
  rows.push_back(
      {"frames (dropped)",
       std::to_string(e.num_frames) + " (" + std::to_string(d.dropped_frames.size()) + ")", ""});
  rows.push_back(
      {"base rotation RMS / max",
       FormatFixed(e.base_rotation_rms_deg, 3) + " / " + FormatFixed(e.base_rotation_max_deg, 3),
       "deg"});
  rows.push_back({"base translation RMS / max",
                  FormatFixed(e.base_translation_rms_mm, 2) + " / " +
                      FormatFixed(e.base_translation_max_mm, 2),
                  "mm"});
  if (!e.segmentation_scored) {
    rows.push_back({"points on true part", "not scored (a torso joint)", ""});
    return FormatMetricTable(title, rows);
  }
  rows.push_back({"points on true part", FormatFixed(e.points_on_true_part, 4), "fraction"});
  rows.push_back(
      {"... beyond 3 cm of the joint",
       FormatFixed(e.points_on_true_part_far, 4) + " of " + std::to_string(e.num_points_far),
       "fraction"});
  rows.push_back(
      {"... within 3 cm",
       FormatFixed(e.points_on_true_part_near, 4) + " of " + std::to_string(e.num_points_near),
       "fraction"});
  return FormatMetricTable(title, rows);
}

}  // namespace sfsat
