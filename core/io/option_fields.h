// Options structs list their fields once, and that list gives the JSON (and so YAML)
// binding in both directions and the rows of the documentation table.
//
// The list is a static member template beside the fields:
//
//   struct CspSegmentationOptions {
//     double max_distance_m = 0.05;  // what it trades (the header comment)
//     double ambiguity_ratio = 1.5;
//     Status Check() const;
//
//     template <typename Visitor>
//     static void VisitFields(Visitor& v) {
//       v.Field("max_distance_m", &CspSegmentationOptions::max_distance_m, "m",
//               "CSPs farther than this from every model point get no part");
//       v.Field("ambiguity_ratio", &CspSegmentationOptions::ambiguity_ratio, "",
//               "CSPs nearly as close to another part's points get no part");
//     }
//   };
//
// v.Field(key, member, unit, meaning) is one value; v.Group(key, member) nests an
// options struct that has its own VisitFields. Field types: bool, int, unsigned,
// int64_t, double, std::string, std::vector<int>, std::optional<std::vector<double>>,
// std::map<std::string, std::pair<double, double>>, and enums that name their values
// with a function found by argument-dependent lookup beside the enum:
//
//   constexpr std::array<std::pair<LimbStageOrder, const char*>, 2> EnumNames(LimbStageOrder) {
//     return {{{LimbStageOrder::kSequential, "sequential"},
//              {LimbStageOrder::kIndependent, "independent"}}};
//   }
//
// Members that are not configuration (callbacks, boxes computed per call, switches the
// caller sets) are left out of the list.
//
// Reading (SetOptionFields, OptionsFromJson) takes the keys given and leaves the others;
// unknown keys and values of the wrong type are errors that name the dotted key
// ("alignment.use_bakward: unknown option"); the ranges are then checked by the
// struct's Check().
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/io/json_fields.h"
#include "core/util/status.h"

namespace sfsat {

// ------------------------------------------------------------------ values --

// How one field type is written to and read from JSON. Read's errors name key.
template <typename T, typename Enable = void>
struct OptionValue;

template <>
struct OptionValue<bool> {
  static nlohmann::json Write(bool value) { return value; }
  static Status Read(const nlohmann::json& j, const std::string& key, bool* out);
};
template <>
struct OptionValue<int> {
  static nlohmann::json Write(int value) { return value; }
  static Status Read(const nlohmann::json& j, const std::string& key, int* out);
};
template <>
struct OptionValue<unsigned> {
  static nlohmann::json Write(unsigned value) { return value; }
  static Status Read(const nlohmann::json& j, const std::string& key, unsigned* out);
};
template <>
struct OptionValue<int64_t> {
  static nlohmann::json Write(int64_t value) { return value; }
  static Status Read(const nlohmann::json& j, const std::string& key, int64_t* out);
};
template <>
struct OptionValue<double> {
  static nlohmann::json Write(double value) { return value; }
  static Status Read(const nlohmann::json& j, const std::string& key, double* out);
};
template <>
struct OptionValue<std::string> {
  static nlohmann::json Write(const std::string& value) { return value; }
  static Status Read(const nlohmann::json& j, const std::string& key, std::string* out);
};
template <>
struct OptionValue<std::vector<int>> {
  static nlohmann::json Write(const std::vector<int>& value) { return value; }
  static Status Read(const nlohmann::json& j, const std::string& key, std::vector<int>* out);
};
// null (unset) or an array of numbers.
template <>
struct OptionValue<std::optional<std::vector<double>>> {
  static nlohmann::json Write(const std::optional<std::vector<double>>& value);
  static Status Read(const nlohmann::json& j, const std::string& key,
                     std::optional<std::vector<double>>* out);
};
// {name: [min, max], ...}; a given map replaces the whole map.
template <>
struct OptionValue<std::map<std::string, std::pair<double, double>>> {
  using Ranges = std::map<std::string, std::pair<double, double>>;
  static nlohmann::json Write(const Ranges& value);
  static Status Read(const nlohmann::json& j, const std::string& key, Ranges* out);
};

// "\"a\" or \"b\"", "\"a\", \"b\" or \"c\"".
std::string QuotedAlternatives(const std::vector<std::string>& names);
// The names of an enum's values, in their order (EnumNames found by ADL).
template <typename E>
std::vector<std::string> EnumValueNames() {
  std::vector<std::string> names;
  for (const auto& [value, name] : EnumNames(E{})) names.push_back(name);
  return names;
}
template <typename E>
const char* EnumName(E value) {
  for (const auto& [v, name] : EnumNames(E{})) {
    if (v == value) return name;
  }
  return "";
}

template <typename E>
struct OptionValue<E, std::enable_if_t<std::is_enum_v<E>>> {
  static nlohmann::json Write(E value) { return EnumName(value); }
  static Status Read(const nlohmann::json& j, const std::string& key, E* out) {
    if (j.is_string()) {
      for (const auto& [value, name] : EnumNames(E{})) {
        if (j.get<std::string>() == name) {
          *out = value;
          return Status::Ok();
        }
      }
    }
    return Status::Error(key + ": expected " + QuotedAlternatives(EnumValueNames<E>()) + ", got " +
                         JsonText(j, -1));
  }
};

// ---------------------------------------------------------------- visitors --

namespace option_fields_internal {

std::string JoinKey(const std::string& prefix, const char* name);
const char* KindName(const nlohmann::json& j);

template <typename S>
class JsonWriter {
 public:
  JsonWriter(const S& options, nlohmann::json* out) : options_(options), out_(out) {}
  template <typename M>
  void Field(const char* key, M S::*member, const char* /*unit*/, const char* /*meaning*/) {
    (*out_)[key] = OptionValue<M>::Write(options_.*member);
  }
  template <typename M>
  void Group(const char* key, M S::*member) {
    nlohmann::json nested = nlohmann::json::object();
    JsonWriter<M> writer(options_.*member, &nested);
    M::VisitFields(writer);
    (*out_)[key] = std::move(nested);
  }

 private:
  const S& options_;
  nlohmann::json* out_;
};

template <typename S>
Status ReadFields(const nlohmann::json& given, const std::string& path, S* options);

// Reads the one field named `name` (if S has it) from `value`.
template <typename S>
class FieldReader {
 public:
  FieldReader(const std::string& name, const nlohmann::json& value, const std::string& key,
              S* options)
      : name_(name), value_(value), key_(key), options_(options) {}
  template <typename M>
  void Field(const char* key, M S::*member, const char* /*unit*/, const char* /*meaning*/) {
    if (found_ || name_ != key) return;
    found_ = true;
    status_ = OptionValue<M>::Read(value_, key_, &(options_->*member));
  }
  template <typename M>
  void Group(const char* key, M S::*member) {
    if (found_ || name_ != key) return;
    found_ = true;
    status_ = ReadFields(value_, key_, &(options_->*member));
  }
  bool found() const { return found_; }
  const Status& status() const { return status_; }

 private:
  const std::string& name_;
  const nlohmann::json& value_;
  const std::string& key_;
  S* options_;
  bool found_ = false;
  Status status_;
};

template <typename S>
Status ReadFields(const nlohmann::json& given, const std::string& path, S* options) {
  if (!given.is_object()) {
    return Status::Error((path.empty() ? std::string("options") : path) +
                         ": expected an object, got " + KindName(given));
  }
  for (auto it = given.begin(); it != given.end(); ++it) {
    const std::string key = JoinKey(path, it.key().c_str());
    FieldReader<S> reader(it.key(), *it, key, options);
    S::VisitFields(reader);
    if (!reader.found()) return Status::Error(key + ": unknown option");
    SFSAT_RETURN_IF_ERROR(reader.status());
  }
  return Status::Ok();
}

}  // namespace option_fields_internal

// One row of an options table: the dotted key, its value in JSON, its unit and
// what it does. enum_names lists an enum field's accepted values.
struct OptionRow {
  std::string key;
  nlohmann::json value;
  std::string unit;
  std::string meaning;
  std::vector<std::string> enum_names;
};

namespace option_fields_internal {

template <typename S>
class RowCollector {
 public:
  RowCollector(const S& options, std::string prefix, std::vector<OptionRow>* rows)
      : options_(options), prefix_(std::move(prefix)), rows_(rows) {}
  template <typename M>
  void Field(const char* key, M S::*member, const char* unit, const char* meaning) {
    OptionRow row{
        JoinKey(prefix_, key), OptionValue<M>::Write(options_.*member), unit, meaning, {}};
    if constexpr (std::is_enum_v<M>) row.enum_names = EnumValueNames<M>();
    rows_->push_back(std::move(row));
  }
  template <typename M>
  void Group(const char* key, M S::*member) {
    RowCollector<M> nested(options_.*member, JoinKey(prefix_, key), rows_);
    M::VisitFields(nested);
  }

 private:
  const S& options_;
  std::string prefix_;
  std::vector<OptionRow>* rows_;
};

}  // namespace option_fields_internal

// ------------------------------------------------------------------- API --

// Every field of options, nested groups as objects.
template <typename S>
nlohmann::json OptionsToJson(const S& options) {
  nlohmann::json j = nlohmann::json::object();
  option_fields_internal::JsonWriter<S> writer(options, &j);
  S::VisitFields(writer);
  return j;
}

// Sets the fields given in j (an object of keys; nested groups as objects) and
// keeps the others. Errors name the dotted key. No range check.
template <typename S>
Status SetOptionFields(const nlohmann::json& j, S* options) {
  return option_fields_internal::ReadFields(j, "", options);
}

// SetOptionFields, then options->Check().
template <typename S>
Status OptionsFromJson(const nlohmann::json& j, S* options) {
  SFSAT_RETURN_IF_ERROR(SetOptionFields(j, options));
  return options->Check();
}

// One row per field of options (depth first, in list order) with its current value.
template <typename S>
std::vector<OptionRow> OptionRows(const S& options) {
  std::vector<OptionRow> rows;
  option_fields_internal::RowCollector<S> collector(options, "", &rows);
  S::VisitFields(collector);
  return rows;
}

// The rows as a Markdown table: | key | default | unit | meaning |, an enum's
// accepted values appended to its meaning.
std::string OptionsTableMarkdown(const std::vector<OptionRow>& rows);

}  // namespace sfsat
