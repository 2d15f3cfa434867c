#include "renderer/avatar/avatar.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "core/io/text_file.h"
#include "core/io/yaml_keys.h"

namespace sfsat {

std::vector<BodyPart> Avatar::VertexParts() const {
  const std::vector<BodyPart> joint_parts = JointParts(skeleton);
  std::vector<BodyPart> parts(mesh.num_vertices(), BodyPart::kTorso);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    int best = 0;
    for (int i = 1; i < kMaxInfluences; ++i)
      if (mesh.weights[v][i] > mesh.weights[v][best]) best = i;
    const int joint = mesh.joints[v][best];
    if (joint < static_cast<int>(joint_parts.size())) parts[v] = joint_parts[joint];
  }
  return parts;
}

StatusOr<RoleMap> ReadRoleMap(const std::string& path) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  if (!IsRegularFile(path)) return Status::Error(path + ": cannot open role map (no such file)");
  SFSAT_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    return Status::Error(path + ": malformed YAML: line " + std::to_string(e.mark.line + 1) +
                         ": nested deeper than " + std::to_string(e.depth() - 1) + " levels");
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": malformed YAML: " + e.what());
  }
  SFSAT_RETURN_IF_ERROR(CheckYamlKeysUnique(text, path));
  if (!root.IsMap())
    return Status::Error(path +
                         ": expected a mapping from canonical role to joint name "
                         "(e.g. 'left_elbow: LowerArm.L')");
  RoleMap roles;
  std::set<std::string> joints_used;
  try {
    for (const auto& entry : root) {
      if (!entry.first.IsScalar()) return Status::Error(path + ": a key is not a role name");
      const std::string role = entry.first.as<std::string>();
      if (!IsCanonicalRole(role)) {
        std::string known;
        for (const std::string& r : CanonicalRoles()) known += " " + r;
        return Status::Error(path + ": key '" + role + "': unknown role (expected one of:" + known +
                             ")");
      }
      if (entry.second.IsNull()) continue;  // explicitly unmapped
      if (!entry.second.IsScalar())
        return Status::Error(path + ": key '" + role + "': expected a joint name");
      const std::string joint = entry.second.as<std::string>();
      if (joint.empty()) return Status::Error(path + ": key '" + role + "': empty joint name");
      if (roles.count(role)) return Status::Error(path + ": key '" + role + "': given twice");
      if (!joints_used.insert(joint).second)
        return Status::Error(path + ": key '" + role + "': joint '" + joint +
                             "' already has another role");
      roles[role] = joint;
    }
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": malformed role map: " + e.what());
  }
  return roles;
}

Status ApplyRoleMap(const RoleMap& roles, Skeleton* skeleton) {
  std::vector<std::string> new_roles(skeleton->num_joints());
  for (const auto& [role, joint_name] : roles) {
    if (!IsCanonicalRole(role)) return Status::Error("role map: unknown role '" + role + "'");
    const int j = skeleton->FindJoint(joint_name);
    if (j < 0)
      return Status::Error("role map: role '" + role + "': the skeleton has no joint named '" +
                           joint_name + "'");
    if (!new_roles[j].empty())
      return Status::Error("role map: joint '" + joint_name + "' given roles '" + new_roles[j] +
                           "' and '" + role + "'");
    new_roles[j] = role;
  }
  for (int j = 0; j < skeleton->num_joints(); ++j)
    skeleton->mutable_joints()[j].role = new_roles[j];
  return Status::Ok();
}

}  // namespace sfsat
