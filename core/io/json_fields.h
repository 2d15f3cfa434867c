// Reading fields of a JSON document (nlohmann) with errors that name the file and
// the field: "<file>: field '<path>': expected <what>", e.g.
//   "m/model.json: field 'joints[2].type': expected \"ball\" or \"hinge\"".
// `path` is the field's dotted/indexed path as the message should show it.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "core/util/status.h"

namespace sfsat {

class JsonFieldReader {
 public:
  explicit JsonFieldReader(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }
  Status Error(const std::string& field, const std::string& expected) const;

  Status Get(const nlohmann::json& object, const char* key, const std::string& path,
             const nlohmann::json** out) const;
  // An integer in [-2^30, 2^30].
  Status Int(const nlohmann::json& object, const char* key, const std::string& path,
             int* out) const;
  Status Double(const nlohmann::json& object, const char* key, const std::string& path,
                double* out) const;  // finite
  Status Bool(const nlohmann::json& object, const char* key, const std::string& path,
              bool* out) const;
  Status String(const nlohmann::json& object, const char* key, const std::string& path,
                std::string* out) const;
  Status Vec3(const nlohmann::json& object, const char* key, const std::string& path,
              Eigen::Vector3d* out) const;  // [x, y, z], finite
  Status Array(const nlohmann::json& object, const char* key, const std::string& path,
               const nlohmann::json** out) const;
  Status Object(const nlohmann::json& object, const char* key, const std::string& path,
                const nlohmann::json** out) const;

 private:
  std::string file_;
};

// "name[i].member" (member may be empty: "name[i]").
std::string IndexedField(const std::string& name, size_t i, const std::string& member);

// Reads and parses a JSON file; errors name the file ("cannot open", "malformed JSON").
StatusOr<nlohmann::json> ReadJsonFile(const std::string& path);

}  // namespace sfsat
