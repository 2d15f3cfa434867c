// Reading fields of a JSON document (nlohmann) with errors that name the file and
// the field: "<file>: field '<path>': expected <what>", e.g.
//   "m/model.json: field 'joints[2].type': expected \"ball\" or \"hinge\"".
// `path` is the field's dotted/indexed path as the message should show it.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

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
  // Fails naming the first key of object that is not in `known`: the readers of
  // sfsat's JSON formats treat an unknown key (a typo, a field of another
  // version) as an error, like the YAML readers. `path` is the object's field
  // path ("" for the document): "m/model.json: field 'parts[0].colour': unknown
  // key (expected one of: id, name, parent)".
  Status KnownKeys(const nlohmann::json& object, const std::string& path,
                   std::initializer_list<std::string_view> known) const;

 private:
  std::string file_;
};

// "name[i].member" (member may be empty: "name[i]").
std::string IndexedField(const std::string& name, size_t i, const std::string& member);

// The text of j as nlohmann's dump(indent) writes it, except that bytes of a string
// that are not valid UTF-8 (a name or a path taken from a YAML file or from the
// command line) are written as U+FFFD, so that writing never throws.
std::string JsonText(const nlohmann::json& j, int indent = 2);

// Deepest nesting of arrays and objects a JSON file read by sfsat may have. The
// documents sfsat reads nest a few levels; the bound keeps recursive consumers of
// a parsed document (and tinygltf's) off the end of the stack.
inline constexpr int kMaxJsonNestingDepth = 256;

// The deepest nesting of '[' and '{' in JSON text (brackets inside strings do not
// count), by a linear scan that stops once `limit` is exceeded (returning
// limit + 1). The text need not be valid JSON.
int JsonNestingDepth(std::string_view text, int limit);
// An error "<file>: JSON nested deeper than <limit> levels" when the text nests
// deeper than `limit`; OK otherwise.
Status CheckJsonNestingDepth(std::string_view text, const std::string& file,
                             int limit = kMaxJsonNestingDepth);

// Parses JSON text: nesting bounded by kMaxJsonNestingDepth, and a key given twice
// in one object is an error, "<file>: key 'a.b' is given twice" (nlohmann would
// keep the last silently); a syntax error reads "<file>: malformed JSON: ...".
StatusOr<nlohmann::json> ParseJsonText(const std::string& text, const std::string& file);

// Reads and parses a JSON file as ParseJsonText; errors name the file ("cannot
// open", "malformed JSON", "is given twice").
StatusOr<nlohmann::json> ReadJsonFile(const std::string& path);

}  // namespace sfsat
