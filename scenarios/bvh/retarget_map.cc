// ReadRetargetMap (retarget.h): a BVH joint map from YAML, with errors that
// name the file, the field and its line.
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <string>

#include "core/io/text_file.h"
#include "core/io/yaml_keys.h"
#include "core/skeleton/body_model.h"
#include "scenarios/bvh/retarget.h"

namespace sfsat {
namespace {

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a sequence";
  return "'" + node.Scalar() + "'";
}

Status YamlError(const std::string& path, const std::string& field, const YAML::Node& node,
                 const std::string& what) {
  std::string where = path + ": field '" + field + "'";
  if (node.IsDefined() && node.Mark().line >= 0) {
    where += " (line " + std::to_string(node.Mark().line + 1) + ")";
  }
  return Status::Error(where + ": " + what);
}

}  // namespace

StatusOr<RetargetOptions> ReadRetargetMap(const std::string& yaml_path) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(yaml_path));
  if (!IsRegularFile(yaml_path)) {
    return Status::Error(yaml_path + ": cannot open the joint map (no such file)");
  }
  SFSAT_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(yaml_path));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    return Status::Error(yaml_path + ": YAML syntax error (line " +
                         std::to_string(e.mark.line + 1) + "): nested deeper than " +
                         std::to_string(e.depth() - 1) + " levels");
  } catch (const YAML::Exception& e) {
    return Status::Error(yaml_path + ": YAML syntax error (line " +
                         std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
  SFSAT_RETURN_IF_ERROR(CheckYamlKeysUnique(text, yaml_path));
  if (!root.IsMap()) {
    return Status::Error(yaml_path + ": expected a map with 'joints', got " + Describe(root));
  }
  RetargetOptions options;
  try {
    static const std::set<std::string> kKnown = {"units_to_m", "up_axis", "rest_pose",
                                                 "hinges",     "joints",  "description"};
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (!kKnown.count(key)) {
        return YamlError(yaml_path, key, kv.first,
                         "unknown field (expected units_to_m, up_axis, rest_pose, hinges, "
                         "joints, description)");
      }
    }
    if (const YAML::Node units = root["units_to_m"]; units.IsDefined()) {
      double v = 0.0;
      if (!units.IsScalar() || !YAML::convert<double>::decode(units, v) || !std::isfinite(v) ||
          v < 0.0) {
        return YamlError(
            yaml_path, "units_to_m", units,
            "expected a number >= 0 (metres per BVH unit, 0 = infer), got " + Describe(units));
      }
      options.bvh_units_to_m = v;
    }
    if (const YAML::Node up = root["up_axis"]; up.IsDefined()) {
      const std::string axis = up.IsScalar() ? up.Scalar() : "";
      if (axis == "y" || axis == "Y") {
        options.bvh_y_up = true;
      } else if (axis == "z" || axis == "Z") {
        options.bvh_y_up = false;
      } else {
        return YamlError(yaml_path, "up_axis", up, "expected y or z, got " + Describe(up));
      }
    }
    if (const YAML::Node rest = root["rest_pose"]; rest.IsDefined()) {
      int frame = -1;
      if (rest.IsScalar() && rest.Scalar() == "zero") {
        options.rest_frame = -1;
      } else if (rest.IsScalar() && YAML::convert<int>::decode(rest, frame) && frame >= 0) {
        options.rest_frame = frame;
      } else {
        return YamlError(
            yaml_path, "rest_pose", rest,
            "expected zero (the zero pose) or a source frame number >= 0, got " + Describe(rest));
      }
    }
    if (const YAML::Node hinges = root["hinges"]; hinges.IsDefined()) {
      const std::string mode = hinges.IsScalar() ? hinges.Scalar() : "";
      if (mode != "project" && mode != "free") {
        return YamlError(yaml_path, "hinges", hinges,
                         "expected project or free, got " + Describe(hinges));
      }
      options.project_hinges = mode == "project";
    }
    if (const YAML::Node d = root["description"]; d.IsDefined() && !d.IsScalar()) {
      return YamlError(yaml_path, "description", d, "expected text, got " + Describe(d));
    }
    const YAML::Node joints = root["joints"];
    if (!joints.IsDefined()) {
      return Status::Error(yaml_path + ": missing field 'joints' (canonical role -> BVH joint)");
    }
    if (!joints.IsMap() || joints.size() == 0) {
      return YamlError(yaml_path, "joints", joints,
                       "expected a non-empty map from canonical role to BVH joint name, got " +
                           Describe(joints));
    }
    for (const auto& kv : joints) {
      const std::string role = kv.first.as<std::string>();
      if (!IsCanonicalRole(role)) {
        return YamlError(yaml_path, "joints." + role, kv.first,
                         "'" + role + "' is not a canonical role (pelvis, left_knee, ...)");
      }
      if (!kv.second.IsScalar() || kv.second.Scalar().empty()) {
        return YamlError(yaml_path, "joints." + role, kv.second,
                         "expected a BVH joint name, got " + Describe(kv.second));
      }
      options.role_to_bvh_joint[role] = kv.second.Scalar();
    }
  } catch (const YAML::Exception& e) {
    return Status::Error(yaml_path + ": (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
  Status check = options.Check();
  if (!check.ok()) return check.WithContext(yaml_path);
  return options;
}

}  // namespace sfsat
