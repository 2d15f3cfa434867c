// Where a command's options come from, in this order: the options struct's
// defaults, a config file (--config FILE, JSON or YAML), the command's shorthand
// flags, then each --set KEY=VALUE. Every source is an object of the struct's keys
// (nested groups as objects, or dotted keys in --set) read through the struct's
// field list (core/io/option_fields.h); a later source overrides an earlier one, and
// a key given twice within one source is an error. Errors name the source and the
// dotted key:
//   "run.yaml: alignment.tau: expected a number, got \"big\""
//   "run.yaml:9: key 'alignment.tau' is given twice (first at line 3)"
//   "--set alignment.use_bakward=false: alignment.use_bakward: unknown option"
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/option_fields.h"
#include "core/util/status.h"

namespace sfsat {

struct OptionSources {
  std::string config_file;                          // JSON or YAML; empty: none
  nlohmann::json flags = nlohmann::json::object();  // the keys the shorthand flags set
  std::vector<std::string> settings;                // "alignment.tau=0.1", in order
};

// Bounds on a YAML config as it becomes JSON: the values it holds once its aliases
// are expanded (a few nested aliases can stand for billions of values), and the
// nesting depth of mappings and sequences. A JSON config's nesting is bounded by
// kMaxJsonNestingDepth (core/io/json_fields.h).
inline constexpr long kMaxYamlConfigNodes = 1'000'000;
inline constexpr int kMaxYamlConfigDepth = 64;

// Reads a config file: JSON when its first non-blank character is '{', else YAML
// (a mapping). YAML scalars become booleans (true / false), numbers or strings;
// quoted scalars stay strings; ~, null and empty values are null. A YAML config
// beyond kMaxYamlConfigNodes values (aliases expanded) or nested deeper than
// kMaxYamlConfigDepth is refused.
StatusOr<nlohmann::json> ReadConfigFile(const std::string& path);
// The same on text; messages start with source_name (the file's path).
StatusOr<nlohmann::json> ParseConfigText(const std::string& text, const std::string& source_name);

// "a.b.c=value" as {"a": {"b": {"c": value}}}: the value as JSON when it parses
// (numbers, true / false, null, arrays, objects), else as a string. Errors name
// the setting.
StatusOr<nlohmann::json> ParseSetting(const std::string& setting);

// One source: its name for messages and its keys.
struct OptionSource {
  std::string name;  // the file's path, "shorthand flags" or "--set KEY=VALUE"
  nlohmann::json keys;
};
// The sources in the order they apply. Reads the config file and parses the
// settings; a key set twice by --set (or a key and a key inside it) is an error.
StatusOr<std::vector<OptionSource>> CollectOptionSources(const OptionSources& sources);

// Applies the sources to *options in order, then runs options->Check().
template <typename S>
Status ApplyOptionSources(const OptionSources& sources, S* options) {
  SFSAT_ASSIGN_OR_RETURN(const std::vector<OptionSource> list, CollectOptionSources(sources));
  for (const OptionSource& source : list) {
    SFSAT_RETURN_IF_ERROR(SetOptionFields(source.keys, options).WithContext(source.name));
  }
  return options->Check();
}

}  // namespace sfsat
