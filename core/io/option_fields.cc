#include "core/io/option_fields.h"

#include <limits>

#include "core/io/json_fields.h"

namespace sfsat {

using json = nlohmann::json;

namespace option_fields_internal {

std::string JoinKey(const std::string& prefix, const char* name) {
  return prefix.empty() ? std::string(name) : prefix + "." + name;
}

const char* KindName(const json& j) {
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

}  // namespace option_fields_internal

namespace {

using option_fields_internal::KindName;

Status Expected(const std::string& key, const std::string& what, const json& got) {
  return Status::Error(key + ": expected " + what + ", got " +
                       (got.is_number() || got.is_string() ? JsonText(got, -1) : KindName(got)));
}

// An integer within [lo, hi]; the message says which kind of integer.
Status ReadInteger(const json& j, const std::string& key, int64_t lo, int64_t hi, const char* what,
                   int64_t* out) {
  if (!j.is_number_integer()) return Expected(key, what, j);
  if (j.is_number_unsigned()) {
    const uint64_t u = j.get<uint64_t>();
    if (u > static_cast<uint64_t>(hi)) return Expected(key, what, j);
    *out = static_cast<int64_t>(u);
    return Status::Ok();
  }
  const int64_t v = j.get<int64_t>();
  if (v < lo || v > hi) return Expected(key, what, j);
  *out = v;
  return Status::Ok();
}

}  // namespace

Status OptionValue<bool>::Read(const json& j, const std::string& key, bool* out) {
  if (!j.is_boolean()) return Expected(key, "a boolean", j);
  *out = j.get<bool>();
  return Status::Ok();
}

Status OptionValue<int>::Read(const json& j, const std::string& key, int* out) {
  int64_t v = 0;
  SFSAT_RETURN_IF_ERROR(ReadInteger(j, key, std::numeric_limits<int>::min(),
                                    std::numeric_limits<int>::max(), "an integer", &v));
  *out = static_cast<int>(v);
  return Status::Ok();
}

Status OptionValue<unsigned>::Read(const json& j, const std::string& key, unsigned* out) {
  int64_t v = 0;
  SFSAT_RETURN_IF_ERROR(
      ReadInteger(j, key, 0, std::numeric_limits<unsigned>::max(), "a non-negative integer", &v));
  *out = static_cast<unsigned>(v);
  return Status::Ok();
}

Status OptionValue<int64_t>::Read(const json& j, const std::string& key, int64_t* out) {
  return ReadInteger(j, key, std::numeric_limits<int64_t>::min(),
                     std::numeric_limits<int64_t>::max(), "an integer", out);
}

Status OptionValue<double>::Read(const json& j, const std::string& key, double* out) {
  if (!j.is_number()) return Expected(key, "a number", j);
  *out = j.get<double>();
  return Status::Ok();
}

Status OptionValue<std::string>::Read(const json& j, const std::string& key, std::string* out) {
  if (!j.is_string()) return Expected(key, "a string", j);
  *out = j.get<std::string>();
  return Status::Ok();
}

namespace {

// An array whose items OptionValue<T> reads; item errors name key[i].
template <typename T>
Status ReadArray(const json& j, const std::string& key, const char* what, std::vector<T>* out) {
  if (!j.is_array()) return Expected(key, what, j);
  std::vector<T> values(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    T value{};
    SFSAT_RETURN_IF_ERROR(OptionValue<T>::Read(j[i], key + "[" + std::to_string(i) + "]", &value));
    values[i] = value;
  }
  *out = std::move(values);
  return Status::Ok();
}

}  // namespace

Status OptionValue<std::vector<int>>::Read(const json& j, const std::string& key,
                                           std::vector<int>* out) {
  return ReadArray(j, key, "an array of integers", out);
}

json OptionValue<std::optional<std::vector<double>>>::Write(
    const std::optional<std::vector<double>>& value) {
  return value ? json(*value) : json(nullptr);
}

Status OptionValue<std::optional<std::vector<double>>>::Read(
    const json& j, const std::string& key, std::optional<std::vector<double>>* out) {
  if (j.is_null()) {
    out->reset();
    return Status::Ok();
  }
  std::vector<double> values;
  SFSAT_RETURN_IF_ERROR(ReadArray(j, key, "an array of numbers or null", &values));
  *out = std::move(values);
  return Status::Ok();
}

json OptionValue<std::map<std::string, std::pair<double, double>>>::Write(const Ranges& value) {
  json j = json::object();
  for (const auto& [name, range] : value) j[name] = {range.first, range.second};
  return j;
}

Status OptionValue<std::map<std::string, std::pair<double, double>>>::Read(const json& j,
                                                                           const std::string& key,
                                                                           Ranges* out) {
  if (!j.is_object()) return Expected(key, "an object {name: [min, max]}", j);
  Ranges ranges;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const json& r = *it;
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number()) {
      return Expected(key + "." + it.key(), "[min, max]", r);
    }
    ranges[it.key()] = {r[0].get<double>(), r[1].get<double>()};
  }
  *out = std::move(ranges);
  return Status::Ok();
}

std::string QuotedAlternatives(const std::vector<std::string>& names) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += "\"" + names[i] + "\"";
  }
  return text;
}

namespace {

// A table cell: '|' would end the cell.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string DefaultCell(const json& value) {
  if (!value.is_string() && !value.is_structured() && !value.is_null()) return JsonText(value, -1);
  std::string cell = "`";
  cell += value.is_string() ? value.get<std::string>() : JsonText(value, -1);
  cell += '`';
  return cell;
}

}  // namespace

std::string OptionsTableMarkdown(const std::vector<OptionRow>& rows) {
  std::string table = "| key | default | unit | meaning |\n|---|---|---|---|\n";
  for (const OptionRow& row : rows) {
    std::string meaning = row.meaning;
    if (!row.enum_names.empty()) {
      meaning += " (";
      for (size_t i = 0; i < row.enum_names.size(); ++i) {
        if (i > 0) meaning += i + 1 == row.enum_names.size() ? " or " : ", ";
        meaning += "`" + row.enum_names[i] + "`";
      }
      meaning += ")";
    }
    table += "| `" + row.key + "` | " + Cell(DefaultCell(row.value)) + " | " + Cell(row.unit) +
             " | " + Cell(meaning) + " |\n";
  }
  return table;
}

}  // namespace sfsat
