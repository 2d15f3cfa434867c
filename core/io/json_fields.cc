#include "core/io/json_fields.h"

#include <algorithm>
#include <cmath>

#include "core/io/text_file.h"

namespace sfsat {

using nlohmann::json;

Status JsonFieldReader::Error(const std::string& field, const std::string& expected) const {
  return Status::Error(file_ + ": field '" + field + "': expected " + expected);
}

Status JsonFieldReader::Get(const json& object, const char* key, const std::string& path,
                            const json** out) const {
  if (!object.is_object() || !object.contains(key)) return Error(path, "a value (missing)");
  *out = &object.at(key);
  return Status::Ok();
}

Status JsonFieldReader::Int(const json& object, const char* key, const std::string& path,
                            int* out) const {
  const json* v = nullptr;
  SFSAT_RETURN_IF_ERROR(Get(object, key, path, &v));
  if (!v->is_number_integer()) return Error(path, "an integer");
  const auto value = v->get<long long>();
  if (value < -(1LL << 30) || value > (1LL << 30)) return Error(path, "an integer in range");
  *out = static_cast<int>(value);
  return Status::Ok();
}

Status JsonFieldReader::Double(const json& object, const char* key, const std::string& path,
                               double* out) const {
  const json* v = nullptr;
  SFSAT_RETURN_IF_ERROR(Get(object, key, path, &v));
  if (!v->is_number()) return Error(path, "a number");
  *out = v->get<double>();
  if (!std::isfinite(*out)) return Error(path, "a finite number");
  return Status::Ok();
}

Status JsonFieldReader::Bool(const json& object, const char* key, const std::string& path,
                             bool* out) const {
  const json* v = nullptr;
  SFSAT_RETURN_IF_ERROR(Get(object, key, path, &v));
  if (!v->is_boolean()) return Error(path, "true or false");
  *out = v->get<bool>();
  return Status::Ok();
}

Status JsonFieldReader::String(const json& object, const char* key, const std::string& path,
                               std::string* out) const {
  const json* v = nullptr;
  SFSAT_RETURN_IF_ERROR(Get(object, key, path, &v));
  if (!v->is_string()) return Error(path, "a string");
  *out = v->get<std::string>();
  return Status::Ok();
}

Status JsonFieldReader::Vec3(const json& object, const char* key, const std::string& path,
                             Eigen::Vector3d* out) const {
  const json* v = nullptr;
  SFSAT_RETURN_IF_ERROR(Get(object, key, path, &v));
  if (!v->is_array() || v->size() != 3) return Error(path, "an array of 3 numbers");
  for (int i = 0; i < 3; ++i) {
    if (!(*v)[i].is_number()) return Error(path, "an array of 3 numbers");
    (*out)[i] = (*v)[i].get<double>();
  }
  if (!out->allFinite()) return Error(path, "finite numbers");
  return Status::Ok();
}

Status JsonFieldReader::Array(const json& object, const char* key, const std::string& path,
                              const json** out) const {
  SFSAT_RETURN_IF_ERROR(Get(object, key, path, out));
  if (!(*out)->is_array()) return Error(path, "an array");
  return Status::Ok();
}

Status JsonFieldReader::Object(const json& object, const char* key, const std::string& path,
                               const json** out) const {
  SFSAT_RETURN_IF_ERROR(Get(object, key, path, out));
  if (!(*out)->is_object()) return Error(path, "an object");
  return Status::Ok();
}

std::string IndexedField(const std::string& name, size_t i, const std::string& member) {
  return name + "[" + std::to_string(i) + "]" + (member.empty() ? "" : "." + member);
}

std::string JsonText(const json& j, int indent) {
  return j.dump(indent, ' ', /*ensure_ascii=*/false, json::error_handler_t::replace);
}

int JsonNestingDepth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return limit + 1;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

Status CheckJsonNestingDepth(std::string_view text, const std::string& file, int limit) {
  if (JsonNestingDepth(text, limit) <= limit) return Status::Ok();
  return Status::Error(file + ": JSON nested deeper than " + std::to_string(limit) + " levels");
}

StatusOr<json> ReadJsonFile(const std::string& path) {
  SFSAT_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  SFSAT_RETURN_IF_ERROR(CheckJsonNestingDepth(text, path));
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    return Status::Error(path + ": malformed JSON: " + e.what());
  }
}

}  // namespace sfsat
