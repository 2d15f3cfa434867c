#include "scenarios/util/yaml_fields.h"

#include <yaml-cpp/depthguard.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/io/text_file.h"
#include "core/io/yaml_keys.h"

namespace sfsat {

YamlField YamlField::Child(const std::string& key) const {
  return YamlField{file, path.empty() ? key : path + "." + key};
}

YamlField YamlField::Index(int i) const {
  return YamlField{file, path + "[" + std::to_string(i) + "]"};
}

Status YamlField::Error(const YAML::Node& node, const std::string& what) const {
  std::string where = file + ": " + (path.empty() ? std::string("document") : path);
  // Undefined (missing) nodes carry no position; yaml-cpp lines are 0-based.
  if (node.IsDefined() && node.Mark().line >= 0) {
    where += " (line " + std::to_string(node.Mark().line + 1) + ")";
  }
  return Status::Error(where + ": " + what);
}

std::string DescribeYamlNode(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing (missing)";
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return "the scalar '" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a sequence of " + std::to_string(node.size());
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined node";
  }
}

StatusOr<YAML::Node> LoadYamlString(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    return Status::Error(source_name + ": malformed YAML at line " +
                         std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": nested deeper than " +
                         std::to_string(e.depth() - 1) + " levels");
  } catch (const YAML::Exception& e) {
    return Status::Error(source_name + ": malformed YAML at line " +
                         std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  SFSAT_RETURN_IF_ERROR(CheckYamlKeysUnique(text, source_name));
  return root;
}

StatusOr<YAML::Node> LoadYamlFile(const std::string& path) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return LoadYamlString(buffer.str(), path);
}

Status CheckMap(const YAML::Node& node, const YamlField& field) {
  if (!node.IsMap()) return field.Error(node, "expected a map, got " + DescribeYamlNode(node));
  return Status::Ok();
}

Status CheckKnownKeys(const YAML::Node& node, const YamlField& field,
                      const std::set<std::string>& allowed) {
  SFSAT_RETURN_IF_ERROR(CheckMap(node, field));
  for (const auto& item : node) {
    if (!item.first.IsScalar()) return field.Error(item.first, "keys must be scalars");
    const std::string key = item.first.Scalar();
    if (!allowed.count(key)) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      return field.Child(key).Error(item.first, "unknown key (expected one of: " + list + ")");
    }
  }
  return Status::Ok();
}

Status ReadDouble(const YAML::Node& node, const YamlField& field, double* out) {
  if (!node.IsScalar())
    return field.Error(node, "expected a number, got " + DescribeYamlNode(node));
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v))
      return field.Error(node, "expected a finite number, got " + node.Scalar());
    *out = v;
    return Status::Ok();
  } catch (const YAML::Exception&) {
    return field.Error(node, "expected a number, got " + DescribeYamlNode(node));
  }
}

Status ReadInt(const YAML::Node& node, const YamlField& field, int* out) {
  if (!node.IsScalar()) {
    return field.Error(node, "expected an integer, got " + DescribeYamlNode(node));
  }
  try {
    *out = node.as<int>();
    return Status::Ok();
  } catch (const YAML::Exception&) {
    return field.Error(node, "expected an integer, got " + DescribeYamlNode(node));
  }
}

Status ReadUint64(const YAML::Node& node, const YamlField& field, uint64_t* out) {
  if (!node.IsScalar() || (!node.Scalar().empty() && node.Scalar()[0] == '-')) {
    return field.Error(node, "expected a non-negative integer, got " + DescribeYamlNode(node));
  }
  try {
    *out = node.as<uint64_t>();
    return Status::Ok();
  } catch (const YAML::Exception&) {
    return field.Error(node, "expected a non-negative integer, got " + DescribeYamlNode(node));
  }
}

Status ReadBool(const YAML::Node& node, const YamlField& field, bool* out) {
  if (!node.IsScalar()) {
    return field.Error(node, "expected true or false, got " + DescribeYamlNode(node));
  }
  try {
    *out = node.as<bool>();
    return Status::Ok();
  } catch (const YAML::Exception&) {
    return field.Error(node, "expected true or false, got " + DescribeYamlNode(node));
  }
}

Status ReadString(const YAML::Node& node, const YamlField& field, std::string* out) {
  if (!node.IsScalar())
    return field.Error(node, "expected a string, got " + DescribeYamlNode(node));
  *out = node.Scalar();
  return Status::Ok();
}

Status ReadVector(const YAML::Node& node, const YamlField& field, int n, std::vector<double>* out) {
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
    return field.Error(node, "expected a sequence of " + std::to_string(n) + " numbers, got " +
                                 DescribeYamlNode(node));
  }
  out->assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    SFSAT_RETURN_IF_ERROR(ReadDouble(node[i], field.Index(i), &(*out)[i]));
  }
  return Status::Ok();
}

Status ReadVector3(const YAML::Node& node, const YamlField& field, Eigen::Vector3d* out) {
  std::vector<double> v;
  SFSAT_RETURN_IF_ERROR(ReadVector(node, field, 3, &v));
  *out = Eigen::Vector3d(v[0], v[1], v[2]);
  return Status::Ok();
}

Status ReadStringList(const YAML::Node& node, const YamlField& field,
                      std::vector<std::string>* out) {
  if (!node.IsSequence()) {
    return field.Error(node, "expected a sequence of strings, got " + DescribeYamlNode(node));
  }
  out->clear();
  for (size_t i = 0; i < node.size(); ++i) {
    std::string s;
    SFSAT_RETURN_IF_ERROR(ReadString(node[i], field.Index(static_cast<int>(i)), &s));
    out->push_back(s);
  }
  return Status::Ok();
}

}  // namespace sfsat
