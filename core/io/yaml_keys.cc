#include "core/io/yaml_keys.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <map>
#include <sstream>
#include <vector>

namespace sfsat {
namespace {

// Follows the parser's events with a stack of open maps and sequences. In a
// map, nodes alternate between key and value; each scalar key is remembered
// with its line until the map closes.
class DuplicateKeyFinder : public YAML::EventHandler {
 public:
  // The first key given twice, as "line N: key 'K' is given twice (first at
  // line M)"; empty when there is none.
  const std::string& duplicate() const { return duplicate_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { OnNode(mark, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { OnNode(mark, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& value) override {
    OnNode(mark, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    OnNode(mark, nullptr);
    Open(/*is_map=*/false);
  }
  void OnSequenceEnd() override { open_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    OnNode(mark, nullptr);
    Open(/*is_map=*/true);
  }
  void OnMapEnd() override { open_.pop_back(); }

 private:
  struct Collection {
    bool is_map = false;
    bool next_is_key = true;
    std::map<std::string, int> key_lines;  // 1-based
  };

  void Open(bool is_map) {
    open_.emplace_back();
    open_.back().is_map = is_map;
  }

  // A node starts at mark; scalar is its text when it is a scalar.
  void OnNode(const YAML::Mark& mark, const std::string* scalar) {
    if (open_.empty() || !open_.back().is_map) return;
    Collection& map = open_.back();
    const bool is_key = map.next_is_key;
    map.next_is_key = !map.next_is_key;
    if (!is_key || scalar == nullptr || !duplicate_.empty()) return;
    const int line = mark.line + 1;
    const auto [seen, inserted] = map.key_lines.emplace(*scalar, line);
    if (!inserted) {
      duplicate_ = "line " + std::to_string(line) + ": key '" + *scalar +
                   "' is given twice (first at line " + std::to_string(seen->second) + ")";
    }
  }

  std::vector<Collection> open_;
  std::string duplicate_;
};

}  // namespace

Status CheckYamlKeysUnique(const std::string& text, const std::string& source) {
  std::istringstream stream(text);
  DuplicateKeyFinder finder;
  try {
    YAML::Parser parser(stream);
    parser.HandleNextDocument(finder);
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": malformed YAML at line " + std::to_string(e.mark.line + 1) +
                         ": " + e.msg);
  }
  if (!finder.duplicate().empty()) return Status::Error(source + ": " + finder.duplicate());
  return Status::Ok();
}

}  // namespace sfsat
