#include "core/io/yaml_keys.h"

#include <gtest/gtest.h>

namespace sfsat {
namespace {

std::string Message(const std::string& text) {
  return CheckYamlKeysUnique(text, "f.yaml").message();
}

TEST(YamlKeysTest, KeysOnceInEachMapPass) {
  // The same key in sibling maps, in a map and its child, and as a value.
  EXPECT_TRUE(CheckYamlKeysUnique("a: {x: 1}\nb: {x: 2}\nx: x\n", "f.yaml").ok());
  EXPECT_TRUE(CheckYamlKeysUnique("list:\n  - {k: 1}\n  - {k: 2}\nk: [k, k]\n", "f.yaml").ok());
  EXPECT_TRUE(CheckYamlKeysUnique("", "f.yaml").ok());
  EXPECT_TRUE(CheckYamlKeysUnique("- a\n- a\n", "f.yaml").ok());
  // An alias is one event, not its expansion: a map merged twice by reference passes.
  EXPECT_TRUE(CheckYamlKeysUnique("base: &b {x: 1}\none: *b\ntwo: *b\n", "f.yaml").ok());
}

TEST(YamlKeysTest, KeyGivenTwiceNamesBothLines) {
  EXPECT_EQ(Message("fps: 30\nname: x\nfps: 60\n"),
            "f.yaml: line 3: key 'fps' is given twice (first at line 1)");
  // Nested in block and flow maps and in a sequence's item.
  EXPECT_EQ(Message("rig:\n  width: 4\n  height: 3\n  width: 5\n"),
            "f.yaml: line 4: key 'width' is given twice (first at line 2)");
  EXPECT_EQ(Message("a: {b: 1, c: 2, b: 3}\n"),
            "f.yaml: line 1: key 'b' is given twice (first at line 1)");
  EXPECT_EQ(Message("keys:\n  - {t: 0}\n  - t: 1\n    e: 2\n    t: 3\n"),
            "f.yaml: line 5: key 't' is given twice (first at line 3)");
  // A map as a key is skipped, and the pairs after it are still checked.
  EXPECT_EQ(Message("? {p: 1}\n: v\nq: 1\nq: 2\n"),
            "f.yaml: line 4: key 'q' is given twice (first at line 3)");
}

TEST(YamlKeysTest, MalformedTextNamesTheLine) {
  EXPECT_EQ(Message("a: [1, 2\n").rfind("f.yaml: malformed YAML at line ", 0), 0u);
}

}  // namespace
}  // namespace sfsat
