#include "metrics/model/model_evaluation.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "core/skeleton/body_model.h"
#include "core/util/format_fixed.h"
#include "metrics/oracle/oracle_model.h"
#include "metrics/shape/point_kd_tree.h"

namespace sfsat {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// The role's true position at the frame, or an error naming the role.
StatusOr<Eigen::Vector3d> TruePosition(const GroundTruth& truth, int frame,
                                       const std::string& role) {
  const int j = truth.skeleton.FindRole(role);
  if (j < 0) return Status::Error("ground truth skeleton: no joint with role '" + role + "'");
  return truth.frames[frame].world_from_joint[j].translation;
}

// A model position of a role: a joint or an end site; false when absent.
bool ModelPosition(const ArticulatedModel& model, const std::string& role, Eigen::Vector3d* p) {
  const int j = model.FindJoint(role);
  if (j >= 0) {
    *p = model.joints[j].position_in_reference_m;
    return true;
  }
  for (const ModelEndSite& s : model.end_sites) {
    if (s.role == role) {
      *p = s.position_in_reference_m;
      return true;
    }
  }
  return false;
}

// The body part a model part stands for: itself, or the torso for a trunk
// segment.
int BodyPartOf(int part_id) { return part_id >= 1 && part_id <= kNumBodyParts ? part_id : 1; }

// Per mesh vertex, the distance to the nearest vertex of another part: how far
// it lies from a boundary between parts (k-d trees of each part's complement).
StatusOr<std::vector<double>> BoundaryDistances(const TriangleMesh& mesh) {
  std::map<int, std::vector<size_t>> by_label;
  for (size_t v = 0; v < mesh.positions_m.size(); ++v) by_label[mesh.part_labels[v]].push_back(v);
  std::vector<double> distance(mesh.positions_m.size(), std::numeric_limits<double>::infinity());
  if (by_label.size() < 2) return distance;
  for (const auto& [label, vertices] : by_label) {
    std::vector<Eigen::Vector3d> others;
    for (size_t v = 0; v < mesh.positions_m.size(); ++v) {
      if (mesh.part_labels[v] != label) others.push_back(mesh.positions_m[v]);
    }
    SFSAT_ASSIGN_OR_RETURN(const PointKdTree tree, PointKdTree::Build(others));
    for (size_t v : vertices) {
      distance[v] = tree.Nearest(mesh.positions_m[v]).distance_m;
    }
  }
  return distance;
}

}  // namespace

Status ModelEvaluationOptions::Check() const {
  if (!(near_joint_m >= 0 && near_joint_m <= 0.2)) {
    return Status::Error("near_joint_m: expected a distance in [0, 0.2] m");
  }
  return Status::Ok();
}

StatusOr<ModelEvaluation> EvaluateModel(const ArticulatedModel& model, const GroundTruth& truth,
                                        int frame, const TriangleMesh& mesh,
                                        const ModelEvaluationOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("model evaluation options"));
  const auto start = std::chrono::steady_clock::now();
  if (frame < 0 || frame >= static_cast<int>(truth.frames.size())) {
    return Status::Error("model evaluation: frame " + std::to_string(frame) +
                         " is not a frame of the ground truth");
  }
  if (!mesh.has_part_labels() || mesh.positions_m.empty()) {
    return Status::Error("model evaluation: the true mesh has no part labels");
  }
  if (model.points.empty()) return Status::Error("model evaluation: the model has no points");
  ModelEvaluation e;
  for (const ModelJoint& joint : model.joints) {
    SFSAT_ASSIGN_OR_RETURN(const Eigen::Vector3d t, TruePosition(truth, frame, joint.role));
    ModelJointScore s;
    s.role = joint.role;
    s.error_m = joint.position_in_reference_m - t;
    s.centre_error_mm = 1e3 * s.error_m.norm();
    if (joint.type == JointType::kHinge) {
      s.hinge = true;
      const Eigen::Vector3d axis =
          TrueHingeAxis(truth.skeleton, truth.frames[frame], truth.skeleton.FindRole(joint.role));
      const double c =
          std::min(1.0, std::abs(axis.dot(joint.hinge_axis_in_reference.normalized())));
      s.axis_error_deg = std::acos(c) * kRadToDeg;
    }
    e.joints.push_back(s);
  }
  for (const ModelEndSite& site : model.end_sites) {
    StatusOr<Eigen::Vector3d> t = TruePosition(truth, frame, site.role);
    if (!t.ok()) continue;
    e.end_sites.push_back({site.role, 1e3 * (site.position_in_reference_m - *t).norm()});
  }
  const struct {
    const char* name;
    const char* from;
    const char* to;
  } kBones[] = {{"left_upper_arm", "left_shoulder", "left_elbow"},
                {"left_lower_arm", "left_elbow", "left_wrist"},
                {"right_upper_arm", "right_shoulder", "right_elbow"},
                {"right_lower_arm", "right_elbow", "right_wrist"},
                {"left_thigh", "left_hip", "left_knee"},
                {"left_shin", "left_knee", "left_ankle"},
                {"right_thigh", "right_hip", "right_knee"},
                {"right_shin", "right_knee", "right_ankle"}};
  for (const auto& bone : kBones) {
    Eigen::Vector3d a, b;
    if (!ModelPosition(model, bone.from, &a) || !ModelPosition(model, bone.to, &b)) continue;
    StatusOr<Eigen::Vector3d> ta = TruePosition(truth, frame, bone.from);
    StatusOr<Eigen::Vector3d> tb = TruePosition(truth, frame, bone.to);
    if (!ta.ok() || !tb.ok()) continue;
    ModelBoneScore s;
    s.name = bone.name;
    s.length_m = (b - a).norm();
    s.true_length_m = (*tb - *ta).norm();
    s.error_percent = 100.0 * (s.length_m - s.true_length_m) / s.true_length_m;
    e.bones.push_back(s);
  }

  SFSAT_ASSIGN_OR_RETURN(const PointKdTree tree, PointKdTree::Build(mesh.positions_m));
  SFSAT_ASSIGN_OR_RETURN(const std::vector<double> boundary, BoundaryDistances(mesh));
  ModelSegmentationScore& seg = e.segmentation;
  int all_ok = 0, far_ok = 0, near_ok = 0;
  std::vector<int> part_far(kNumBodyParts, 0), part_far_ok(kNumBodyParts, 0);
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(model.points.size());
  for (const ModelPoint& p : model.points) {
    positions.push_back(p.position_in_reference_m);
    const int nearest = tree.Nearest(p.position_in_reference_m).index;
    const int true_part = mesh.part_labels[nearest];
    const int part = BodyPartOf(p.part_id);
    const bool ok = part == true_part;
    all_ok += ok;
    if (boundary[nearest] < options.near_joint_m) {
      ++seg.num_near;
      near_ok += ok;
    } else {
      ++seg.num_far;
      far_ok += ok;
      ++part_far[part - 1];
      part_far_ok[part - 1] += ok;
    }
  }
  seg.num_points = static_cast<int>(model.points.size());
  seg.near_joint_m = options.near_joint_m;
  seg.on_true_part = static_cast<double>(all_ok) / seg.num_points;
  seg.on_true_part_far = seg.num_far > 0 ? static_cast<double>(far_ok) / seg.num_far : 0.0;
  seg.on_true_part_near = seg.num_near > 0 ? static_cast<double>(near_ok) / seg.num_near : 0.0;
  for (int p = 0; p < kNumBodyParts; ++p) {
    seg.per_part_far.push_back(part_far[p] > 0 ? static_cast<double>(part_far_ok[p]) / part_far[p]
                                               : 0.0);
  }
  SFSAT_ASSIGN_OR_RETURN(e.chamfer, ComputeChamfer(positions, mesh));
  e.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

nlohmann::json ModelEvaluationToJson(const ModelEvaluation& e) {
  nlohmann::json joints = nlohmann::json::array();
  for (const ModelJointScore& s : e.joints) {
    nlohmann::json j = {{"role", s.role},
                        {"centre_error_mm", s.centre_error_mm},
                        {"centre_error_m", {s.error_m.x(), s.error_m.y(), s.error_m.z()}}};
    if (s.hinge) j["axis_error_deg"] = s.axis_error_deg;
    joints.push_back(j);
  }
  nlohmann::json sites = nlohmann::json::array();
  for (const ModelEndSiteScore& s : e.end_sites) {
    sites.push_back({{"role", s.role}, {"error_mm", s.error_mm}});
  }
  nlohmann::json bones = nlohmann::json::array();
  for (const ModelBoneScore& b : e.bones) {
    bones.push_back({{"bone", b.name},
                     {"length_m", b.length_m},
                     {"true_length_m", b.true_length_m},
                     {"error_percent", b.error_percent}});
  }
  const ModelSegmentationScore& s = e.segmentation;
  nlohmann::json per_part = nlohmann::json::object();
  for (int p = 0; p < kNumBodyParts; ++p) per_part[PartTable()[p].name] = s.per_part_far[p];
  return {{"joints", joints},
          {"end_sites", sites},
          {"bones", bones},
          {"segmentation",
           {{"on_true_part", s.on_true_part},
            {"on_true_part_far", s.on_true_part_far},
            {"on_true_part_near", s.on_true_part_near},
            {"num_points", s.num_points},
            {"num_far", s.num_far},
            {"num_near", s.num_near},
            {"near_joint_m", s.near_joint_m},
            {"per_part_far", per_part}}},
          {"chamfer",
           {{"symmetric_mean_mm", e.chamfer.symmetric.mean_mm},
            {"model_to_mesh_mean_mm", e.chamfer.estimate_to_mesh.mean_mm},
            {"mesh_to_model_mean_mm", e.chamfer.mesh_to_estimate.mean_mm}}},
          {"time_s", e.time_s}};
}

std::string ModelEvaluationTable(const ModelEvaluation& estimate, const ModelEvaluation* oracle,
                                 const nlohmann::json& symmetry_residuals,
                                 const std::string& title) {
  std::ostringstream t;
  t << title << "\n";
  const auto line = [&](const std::string& name, double value, const double* other,
                        const std::string& unit, int digits) {
    std::string label = "  " + name;
    label.resize(std::max<size_t>(label.size() + 1, 36), ' ');
    t << label << FormatFixed(value, digits) << " " << unit;
    if (other) t << "   (oracle " << FormatFixed(*other, digits) << ")";
    t << "\n";
  };
  const auto find = [](const auto& list, const std::string& name, auto key) {
    for (const auto& item : list) {
      if (item.*key == name) return &item;
    }
    return static_cast<decltype(&list.front())>(nullptr);
  };
  for (const ModelJointScore& s : estimate.joints) {
    const ModelJointScore* o =
        oracle ? find(oracle->joints, s.role, &ModelJointScore::role) : nullptr;
    line(s.role + " centre error", s.centre_error_mm, o ? &o->centre_error_mm : nullptr, "mm", 1);
    if (s.hinge) {
      line(s.role + " axis error", s.axis_error_deg, o ? &o->axis_error_deg : nullptr, "deg", 2);
    }
  }
  for (const ModelEndSiteScore& s : estimate.end_sites) {
    const ModelEndSiteScore* o =
        oracle ? find(oracle->end_sites, s.role, &ModelEndSiteScore::role) : nullptr;
    line(s.role + " end site error", s.error_mm, o ? &o->error_mm : nullptr, "mm", 1);
  }
  for (const ModelBoneScore& b : estimate.bones) {
    const ModelBoneScore* o = oracle ? find(oracle->bones, b.name, &ModelBoneScore::name) : nullptr;
    line(b.name + " length error", b.error_percent, o ? &o->error_percent : nullptr, "%", 2);
  }
  if (symmetry_residuals.is_object()) {
    for (const char* key :
         {"shoulder_height_mm", "hip_height_mm", "upper_arm_length_mm", "thigh_length_mm"}) {
      if (symmetry_residuals.contains(key) && symmetry_residuals[key].is_number()) {
        line(std::string("symmetry before merge ") + key, symmetry_residuals[key].get<double>(),
             nullptr, "(left - right)", 1);
      }
    }
  }
  const ModelSegmentationScore& s = estimate.segmentation;
  const ModelSegmentationScore* os = oracle ? &oracle->segmentation : nullptr;
  const double pct_all = 100 * s.on_true_part, pct_far = 100 * s.on_true_part_far,
               pct_near = 100 * s.on_true_part_near;
  double o_all = 0, o_far = 0, o_near = 0;
  if (os) {
    o_all = 100 * os->on_true_part;
    o_far = 100 * os->on_true_part_far;
    o_near = 100 * os->on_true_part_near;
  }
  line("points on true part", pct_all, os ? &o_all : nullptr, "%", 1);
  const std::string near = FormatFixed(100 * s.near_joint_m, 0) + " cm";
  line("... farther than " + near + " from a part boundary", pct_far, os ? &o_far : nullptr, "%",
       1);
  line("... within " + near + " of a part boundary", pct_near, os ? &o_near : nullptr, "%", 1);
  for (int p = 0; p < kNumBodyParts; ++p) {
    const double v = 100 * s.per_part_far[p];
    const double o = os ? 100 * os->per_part_far[p] : 0;
    line(std::string("   ") + PartTable()[p].name + " (far)", v, os ? &o : nullptr, "%", 1);
  }
  const double chamfer = estimate.chamfer.symmetric.mean_mm;
  const double o_chamfer = oracle ? oracle->chamfer.symmetric.mean_mm : 0;
  line("Chamfer mean (points vs mesh)", chamfer, oracle ? &o_chamfer : nullptr, "mm", 2);
  return t.str();
}

}  // namespace sfsat
