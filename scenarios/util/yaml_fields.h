// Checked reading of YAML fields for the scenario, suite and motion-script formats.
//
// Every reader in scenarios/ goes through these helpers so that a bad file gives
// one kind of message: "<file>: <field path> (line N): expected <what>, got <what>".
// Field paths use dots and brackets: "motion.protocol.sway_deg", "keyframes[3].ease".
// yaml-cpp throws on conversions; the helpers catch and turn that into a Status, so
// no exception leaves scenarios/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

// Where a field lives, for error messages.
struct YamlField {
  std::string file;  // source name used as the message prefix
  std::string path;  // dotted path of the field inside the file ("" = document root)

  YamlField Child(const std::string& key) const;
  YamlField Index(int i) const;
  // "<file>: <path> (line N): <what>"; the line comes from the node when it has one.
  Status Error(const YAML::Node& node, const std::string& what) const;
};

// Parses a YAML file; a syntax error names the file and the line, and so does a
// key given twice in one map (core/io/yaml_keys.h).
StatusOr<YAML::Node> LoadYamlFile(const std::string& path);
// Parses YAML text (tests, inline documents); errors use source_name as the file.
StatusOr<YAML::Node> LoadYamlString(const std::string& text, const std::string& source_name);

// Fails naming the first key of the map `node` not in `allowed` (typos are errors).
Status CheckKnownKeys(const YAML::Node& node, const YamlField& field,
                      const std::set<std::string>& allowed);
// Fails unless node is a map.
Status CheckMap(const YAML::Node& node, const YamlField& field);

Status ReadDouble(const YAML::Node& node, const YamlField& field, double* out);
Status ReadInt(const YAML::Node& node, const YamlField& field, int* out);
Status ReadUint64(const YAML::Node& node, const YamlField& field, uint64_t* out);
Status ReadBool(const YAML::Node& node, const YamlField& field, bool* out);
Status ReadString(const YAML::Node& node, const YamlField& field, std::string* out);
// A sequence of exactly n numbers.
Status ReadVector(const YAML::Node& node, const YamlField& field, int n, std::vector<double>* out);
Status ReadVector3(const YAML::Node& node, const YamlField& field, Eigen::Vector3d* out);
Status ReadStringList(const YAML::Node& node, const YamlField& field,
                      std::vector<std::string>* out);

// Overloads so that ReadOptional can dispatch on the output type.
inline Status ReadValue(const YAML::Node& n, const YamlField& f, double* out) {
  return ReadDouble(n, f, out);
}
inline Status ReadValue(const YAML::Node& n, const YamlField& f, int* out) {
  return ReadInt(n, f, out);
}
inline Status ReadValue(const YAML::Node& n, const YamlField& f, uint64_t* out) {
  return ReadUint64(n, f, out);
}
inline Status ReadValue(const YAML::Node& n, const YamlField& f, bool* out) {
  return ReadBool(n, f, out);
}
inline Status ReadValue(const YAML::Node& n, const YamlField& f, std::string* out) {
  return ReadString(n, f, out);
}
inline Status ReadValue(const YAML::Node& n, const YamlField& f, Eigen::Vector3d* out) {
  return ReadVector3(n, f, out);
}
inline Status ReadValue(const YAML::Node& n, const YamlField& f, std::vector<std::string>* out) {
  return ReadStringList(n, f, out);
}

// Reads map[key] into *out when the key is present; leaves *out untouched otherwise.
template <typename T>
Status ReadOptional(const YAML::Node& map, const YamlField& field, const std::string& key, T* out) {
  const YAML::Node child = map[key];
  if (!child.IsDefined()) return Status::Ok();
  return ReadValue(child, field.Child(key), out);
}

// Human-readable YAML type of a node ("a map", "a sequence", "the scalar 'abc'").
std::string DescribeYamlNode(const YAML::Node& node);

}  // namespace sfsat
