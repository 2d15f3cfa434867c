// Duplicate keys in YAML text.
//
// yaml-cpp keeps every pair of a map whose key is given twice, and a lookup
// finds the first, so "fps: 30\nfps: 60" reads as 30 without a word. Every YAML
// reader of sfsat calls CheckYamlKeysUnique on the text it has parsed, so a key
// given twice in one map is an error wherever it appears.
#pragma once

#include <string>

#include "core/util/status.h"

namespace sfsat {

// OK when no map of the first document of text holds a scalar key twice;
// otherwise "<source>: line N: key 'K' is given twice (first at line M)".
// Aliases are not expanded (a linear pass over the parser's events). Text that
// does not parse is reported as "<source>: malformed YAML at line N: ...";
// callers normally parse it first and keep their own message for that case.
Status CheckYamlKeysUnique(const std::string& text, const std::string& source);

}  // namespace sfsat
