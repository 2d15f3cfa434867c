#include "apps/pipeline/option_sources.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/io/json_fields.h"
#include "core/io/text_file.h"

namespace sfsat {
namespace {

using json = nlohmann::json;

std::string Dotted(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Converts YAML nodes to JSON, counting the values it writes (aliases expanded)
// and the nesting depth, both bounded (kMaxYamlConfigNodes, kMaxYamlConfigDepth).
class YamlToJsonConverter {
 public:
  explicit YamlToJsonConverter(std::string source) : source_(std::move(source)) {}

  // A YAML node as JSON; map keys must be scalars and given once.
  Status Convert(const YAML::Node& node, const std::string& path, int depth, json* out) {
    if (++num_nodes_ > kMaxYamlConfigNodes) {
      return Error(node, "more than " + std::to_string(kMaxYamlConfigNodes) +
                             " values once aliases are expanded (nested aliases?)");
    }
    if (depth > kMaxYamlConfigDepth) {
      return Error(node, "'" + path + "' is nested deeper than " +
                             std::to_string(kMaxYamlConfigDepth) + " levels");
    }
    switch (node.Type()) {
      case YAML::NodeType::Map:
        return ConvertMap(node, path, depth, out);
      case YAML::NodeType::Sequence:
        return ConvertSequence(node, path, depth, out);
      case YAML::NodeType::Scalar:
        return ConvertScalar(node, path, out);
      default:
        *out = nullptr;
        return Status::Ok();
    }
  }

 private:
  Status Error(const YAML::Node& node, const std::string& what) const {
    return Status::Error(source_ + ":" + std::to_string(node.Mark().line + 1) + ": " + what);
  }

  Status ConvertMap(const YAML::Node& node, const std::string& path, int depth, json* out) {
    *out = json::object();
    std::map<std::string, int> lines;  // of the keys seen, 1-based
    for (const auto& kv : node) {
      const int line = kv.first.Mark().line + 1;
      if (!kv.first.IsScalar()) {
        return Status::Error(source_ + ":" + std::to_string(line) + ": expected a key name");
      }
      const std::string key = kv.first.Scalar();
      const std::string dotted = Dotted(path, key);
      const auto [seen, inserted] = lines.emplace(key, line);
      if (!inserted) {
        return Status::Error(source_ + ":" + std::to_string(line) + ": key '" + dotted +
                             "' is given twice (first at line " + std::to_string(seen->second) +
                             ")");
      }
      SFSAT_RETURN_IF_ERROR(Convert(kv.second, dotted, depth + 1, &(*out)[key]));
    }
    return Status::Ok();
  }

  Status ConvertSequence(const YAML::Node& node, const std::string& path, int depth, json* out) {
    *out = json::array();
    for (size_t i = 0; i < node.size(); ++i) {
      json item;
      SFSAT_RETURN_IF_ERROR(
          Convert(node[i], path + "[" + std::to_string(i) + "]", depth + 1, &item));
      out->push_back(std::move(item));
    }
    return Status::Ok();
  }

  Status ConvertScalar(const YAML::Node& node, const std::string& path, json* out) const {
    const std::string& text = node.Scalar();
    *out = text;
    if (node.Tag() == "!") return Status::Ok();  // quoted: a string
    // YAML's spellings of NaN and infinity: no option takes a value that is not
    // finite, and as a string it would be reported as the wrong type.
    static const std::set<std::string> kNonFinite = {".nan",  ".NaN",  ".NAN",  ".inf",
                                                     ".Inf",  ".INF",  "+.inf", "+.Inf",
                                                     "+.INF", "-.inf", "-.Inf", "-.INF"};
    if (kNonFinite.count(text)) {
      return Error(node, "'" + path + "': expected a finite number, got the non-finite " + text);
    }
    if (text == "true" || text == "false") {
      *out = text == "true";
    } else {
      const json number = json::parse(text, nullptr, /*allow_exceptions=*/false);
      if (!number.is_discarded() && number.is_number()) *out = number;
    }
    return Status::Ok();
  }

  std::string source_;
  long num_nodes_ = 0;
};

StatusOr<json> ParseYamlConfig(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    return Status::Error(source + ":" + std::to_string(e.mark.line + 1) +
                         ": not valid YAML: nested deeper than " + std::to_string(e.depth() - 1) +
                         " levels");
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ":" + std::to_string(e.mark.line + 1) +
                         ": not valid YAML: " + e.msg);
  }
  if (root.IsNull()) return json::object();  // an empty file sets nothing
  if (!root.IsMap()) return Status::Error(source + ": expected a mapping of option keys");
  json j;
  SFSAT_RETURN_IF_ERROR(YamlToJsonConverter(source).Convert(root, "", 1, &j));
  return j;
}

// The dotted key of a setting ("a.b.c=1" -> "a.b.c").
std::string SettingKey(const std::string& setting) { return setting.substr(0, setting.find('=')); }

bool SameOrNested(const std::string& a, const std::string& b) {
  const auto within = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
           inner[outer.size()] == '.';
  };
  return a == b || within(a, b) || within(b, a);
}

}  // namespace

StatusOr<json> ParseConfigText(const std::string& text, const std::string& source_name) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') return ParseJsonText(text, source_name);
  return ParseYamlConfig(text, source_name);
}

StatusOr<json> ReadConfigFile(const std::string& path) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open the config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseConfigText(buffer.str(), path);
}

StatusOr<json> ParseSetting(const std::string& setting) {
  const std::string source = "--set " + setting;
  const size_t eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) {
    return Status::Error(source + ": expected KEY=VALUE (e.g. alignment.tau=0.1)");
  }
  const std::string text = setting.substr(eq + 1);
  json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;
  std::vector<std::string> parts;
  std::stringstream key(setting.substr(0, eq));
  for (std::string part; std::getline(key, part, '.');) parts.push_back(part);
  if (setting[eq - 1] == '.') parts.push_back("");
  for (const std::string& part : parts) {
    if (part.empty()) return Status::Error(source + ": empty part in the key");
  }
  for (size_t i = parts.size(); i-- > 0;) value = json{{parts[i], std::move(value)}};
  return value;
}

StatusOr<std::vector<OptionSource>> CollectOptionSources(const OptionSources& sources) {
  std::vector<OptionSource> list;
  if (!sources.config_file.empty()) {
    SFSAT_ASSIGN_OR_RETURN(json keys, ReadConfigFile(sources.config_file));
    list.push_back({sources.config_file, std::move(keys)});
  }
  if (!sources.flags.empty()) list.push_back({"shorthand flags", sources.flags});
  for (size_t i = 0; i < sources.settings.size(); ++i) {
    const std::string& setting = sources.settings[i];
    SFSAT_ASSIGN_OR_RETURN(json keys, ParseSetting(setting));
    for (size_t k = 0; k < i; ++k) {
      if (SameOrNested(SettingKey(setting), SettingKey(sources.settings[k]))) {
        return Status::Error("--set " + setting + ": " + SettingKey(setting) +
                             " is already set by --set " + sources.settings[k]);
      }
    }
    list.push_back({"--set " + setting, std::move(keys)});
  }
  return list;
}

}  // namespace sfsat
