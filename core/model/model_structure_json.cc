#include "core/model/model_structure_json.h"

#include <cmath>
#include <string>
#include <vector>

namespace sfsat {
namespace {

using nlohmann::json;

json Vec3Json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

void AddModelStructureJson(const ArticulatedModel& model, const ModelStructureJsonOptions& options,
                           json* out) {
  json parts = json::array();
  for (const ModelPart& part : model.parts) {
    parts.push_back({{"id", part.id}, {"name", part.name}, {"parent", part.parent_id}});
  }
  (*out)["parts"] = parts;
  json joints = json::array();
  for (const ModelJoint& joint : model.joints) {
    json jj = {{"role", joint.role}, {"child_part", joint.child_part_id}};
    if (options.joint_parent_part) {
      const int child = model.FindPart(joint.child_part_id);
      jj["parent_part"] = child >= 0 ? model.parts[child].parent_id : 0;
    }
    jj["type"] = JointTypeName(joint.type);
    jj["position_m"] = Vec3Json(joint.position_in_reference_m);
    if (joint.type == JointType::kHinge) jj["hinge_axis"] = Vec3Json(joint.hinge_axis_in_reference);
    joints.push_back(jj);
  }
  (*out)["joints"] = joints;
  (*out)["torso_pivot_m"] = Vec3Json(model.torso_pivot_in_reference_m);
  json end_sites = json::array();
  for (const ModelEndSite& site : model.end_sites) {
    end_sites.push_back({{"role", site.role},
                         {"part", site.part_id},
                         {"position_m", Vec3Json(site.position_in_reference_m)}});
  }
  (*out)["end_sites"] = end_sites;
  json layout = json::array();
  for (const DofBlock& block : model.DofLayout()) {
    layout.push_back({{"name", block.name}, {"offset", block.offset}, {"size", block.size}});
  }
  (*out)["dof_layout"] = layout;
  if (options.num_dof) (*out)["num_dof"] = model.NumDof();
}

Status ParseModelStructureJson(const JsonFieldReader& r, const json& j,
                               const ModelStructureJsonOptions& options, ArticulatedModel* model) {
  const json* parts = nullptr;
  SFSAT_RETURN_IF_ERROR(r.Array(j, "parts", "parts", &parts));
  for (size_t i = 0; i < parts->size(); ++i) {
    const json& p = (*parts)[i];
    SFSAT_RETURN_IF_ERROR(r.KnownKeys(p, IndexedField("parts", i, ""), {"id", "name", "parent"}));
    ModelPart part;
    SFSAT_RETURN_IF_ERROR(r.Int(p, "id", IndexedField("parts", i, "id"), &part.id));
    SFSAT_RETURN_IF_ERROR(r.String(p, "name", IndexedField("parts", i, "name"), &part.name));
    SFSAT_RETURN_IF_ERROR(r.Int(p, "parent", IndexedField("parts", i, "parent"), &part.parent_id));
    model->parts.push_back(part);
  }
  const json* joints = nullptr;
  SFSAT_RETURN_IF_ERROR(r.Array(j, "joints", "joints", &joints));
  std::vector<int> parent_parts;
  for (size_t i = 0; i < joints->size(); ++i) {
    const json& jj = (*joints)[i];
    SFSAT_RETURN_IF_ERROR(
        options.joint_parent_part
            ? r.KnownKeys(jj, IndexedField("joints", i, ""),
                          {"role", "child_part", "parent_part", "type", "position_m", "hinge_axis"})
            : r.KnownKeys(jj, IndexedField("joints", i, ""),
                          {"role", "child_part", "type", "position_m", "hinge_axis"}));
    ModelJoint joint;
    SFSAT_RETURN_IF_ERROR(r.String(jj, "role", IndexedField("joints", i, "role"), &joint.role));
    SFSAT_RETURN_IF_ERROR(
        r.Int(jj, "child_part", IndexedField("joints", i, "child_part"), &joint.child_part_id));
    if (options.joint_parent_part) {
      int parent_part = 0;
      SFSAT_RETURN_IF_ERROR(
          r.Int(jj, "parent_part", IndexedField("joints", i, "parent_part"), &parent_part));
      parent_parts.push_back(parent_part);
    }
    std::string type;
    SFSAT_RETURN_IF_ERROR(r.String(jj, "type", IndexedField("joints", i, "type"), &type));
    if (type == "ball") {
      joint.type = JointType::kBall;
    } else if (type == "hinge") {
      joint.type = JointType::kHinge;
    } else {
      return r.Error(IndexedField("joints", i, "type"),
                     "\"ball\" or \"hinge\", got \"" + type + "\"");
    }
    SFSAT_RETURN_IF_ERROR(r.Vec3(jj, "position_m", IndexedField("joints", i, "position_m"),
                                 &joint.position_in_reference_m));
    if (joint.type == JointType::kHinge) {
      SFSAT_RETURN_IF_ERROR(r.Vec3(jj, "hinge_axis", IndexedField("joints", i, "hinge_axis"),
                                   &joint.hinge_axis_in_reference));
      if (std::abs(joint.hinge_axis_in_reference.norm() - 1.0) > 1e-6) {
        return r.Error(IndexedField("joints", i, "hinge_axis"), "a unit vector");
      }
    }
    model->joints.push_back(joint);
  }
  SFSAT_RETURN_IF_ERROR(
      r.Vec3(j, "torso_pivot_m", "torso_pivot_m", &model->torso_pivot_in_reference_m));
  if (j.contains("end_sites")) {
    const json* end_sites = nullptr;
    SFSAT_RETURN_IF_ERROR(r.Array(j, "end_sites", "end_sites", &end_sites));
    for (size_t i = 0; i < end_sites->size(); ++i) {
      const json& e = (*end_sites)[i];
      SFSAT_RETURN_IF_ERROR(
          r.KnownKeys(e, IndexedField("end_sites", i, ""), {"role", "part", "position_m"}));
      ModelEndSite site;
      SFSAT_RETURN_IF_ERROR(r.String(e, "role", IndexedField("end_sites", i, "role"), &site.role));
      SFSAT_RETURN_IF_ERROR(r.Int(e, "part", IndexedField("end_sites", i, "part"), &site.part_id));
      SFSAT_RETURN_IF_ERROR(r.Vec3(e, "position_m", IndexedField("end_sites", i, "position_m"),
                                   &site.position_in_reference_m));
      model->end_sites.push_back(site);
    }
  }

  // Structure first, so the DOF layout below is derived from a valid tree.
  {
    ArticulatedModel structure;
    structure.parts = model->parts;
    structure.joints = model->joints;
    structure.end_sites = model->end_sites;
    structure.torso_pivot_in_reference_m = model->torso_pivot_in_reference_m;
    const Status status = structure.Validate();
    if (!status.ok()) return Status::Error(r.file() + ": " + status.message());
  }
  for (size_t i = 0; i < parent_parts.size(); ++i) {
    const ModelPart& child = model->parts[model->FindPart(model->joints[i].child_part_id)];
    if (parent_parts[i] != child.parent_id) {
      return r.Error(IndexedField("joints", i, "parent_part"),
                     std::to_string(child.parent_id) + " (the parent of part " +
                         std::to_string(child.id) + " in 'parts'), got " +
                         std::to_string(parent_parts[i]));
    }
  }

  // The DOF layout is derived from the joints; the stored copy is for people and
  // other tools, and must agree.
  const json* layout = nullptr;
  SFSAT_RETURN_IF_ERROR(r.Array(j, "dof_layout", "dof_layout", &layout));
  const std::vector<DofBlock> expected = model->DofLayout();
  if (layout->size() != expected.size()) {
    return r.Error("dof_layout", std::to_string(expected.size()) +
                                     " blocks (root + one per joint), got " +
                                     std::to_string(layout->size()));
  }
  for (size_t i = 0; i < expected.size(); ++i) {
    DofBlock block;
    SFSAT_RETURN_IF_ERROR(
        r.KnownKeys((*layout)[i], IndexedField("dof_layout", i, ""), {"name", "offset", "size"}));
    SFSAT_RETURN_IF_ERROR(
        r.String((*layout)[i], "name", IndexedField("dof_layout", i, "name"), &block.name));
    SFSAT_RETURN_IF_ERROR(
        r.Int((*layout)[i], "offset", IndexedField("dof_layout", i, "offset"), &block.offset));
    SFSAT_RETURN_IF_ERROR(
        r.Int((*layout)[i], "size", IndexedField("dof_layout", i, "size"), &block.size));
    if (block.name != expected[i].name || block.offset != expected[i].offset ||
        block.size != expected[i].size) {
      return r.Error(
          IndexedField("dof_layout", i, ""),
          "{name: \"" + expected[i].name + "\", offset: " + std::to_string(expected[i].offset) +
              ", size: " + std::to_string(expected[i].size) + "} (derived from the joints)");
    }
  }
  if (options.num_dof) {
    int num_dof = 0;
    SFSAT_RETURN_IF_ERROR(r.Int(j, "num_dof", "num_dof", &num_dof));
    if (num_dof != model->NumDof()) {
      return r.Error("num_dof", std::to_string(model->NumDof()) +
                                    " (derived from the joints), got " + std::to_string(num_dof));
    }
  }
  return Status::Ok();
}

}  // namespace sfsat
