#include "core/io/json_fields.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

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

Status JsonFieldReader::KnownKeys(const json& object, const std::string& path,
                                  std::initializer_list<std::string_view> known) const {
  if (!object.is_object()) return Status::Ok();  // the field readers name the type
  for (const auto& item : object.items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    std::string list;
    for (const std::string_view key : known) list += (list.empty() ? "" : ", ") + std::string(key);
    return Status::Error(file_ + ": field '" + (path.empty() ? "" : path + ".") + item.key() +
                         "': unknown key (expected one of: " + list + ")");
  }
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

StatusOr<json> ParseJsonText(const std::string& text, const std::string& file) {
  SFSAT_RETURN_IF_ERROR(CheckJsonNestingDepth(text, file));
  // The parser's events, followed with a stack of open objects and arrays: each
  // object remembers its keys, and the first key given twice is named by its
  // dotted path through the enclosing objects.
  struct Level {
    bool is_object = false;
    std::set<std::string> keys;
    std::string key;  // the latest key of an object
  };
  std::vector<Level> levels;
  std::string duplicate;
  const json::parser_callback_t find_duplicates = [&](int /*depth*/, json::parse_event_t event,
                                                      json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        levels.push_back({event == json::parse_event_t::object_start, {}, {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!levels.empty()) levels.pop_back();
        break;
      case json::parse_event_t::key: {
        Level& level = levels.back();
        level.key = parsed.get<std::string>();
        if (!level.keys.insert(level.key).second && duplicate.empty()) {
          for (const Level& l : levels) {
            if (l.is_object) duplicate += (duplicate.empty() ? "" : ".") + l.key;
          }
        }
        break;
      }
      default:
        break;
    }
    return true;
  };
  try {
    json j = json::parse(text, find_duplicates);
    if (!duplicate.empty()) return Status::Error(file + ": key '" + duplicate + "' is given twice");
    return j;
  } catch (const json::exception& e) {
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
      what = what.substr(bracket + 2);
    }
    return Status::Error(file + ": malformed JSON: " + what);
  }
}

StatusOr<json> ReadJsonFile(const std::string& path) {
  SFSAT_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  return ParseJsonText(text, path);
}

}  // namespace sfsat
