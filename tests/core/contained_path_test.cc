// Names and relative paths read from files (core/io/contained_path.h): what is
// refused, and the message naming the field and the reason.
#include "core/io/contained_path.h"

#include <gtest/gtest.h>

namespace sfsat {
namespace {

TEST(ContainedPathTest, PlainNamesPass) {
  for (const char* name : {"cam00", "kick_small", "a.b", "...", "x..y"}) {
    EXPECT_TRUE(CheckPathComponent(name, "camera").ok()) << name;
  }
}

TEST(ContainedPathTest, NamesThatLeaveTheFolderAreRefused) {
  EXPECT_EQ(CheckPathComponent("", "camera").message(), "camera '': not a plain file name (empty)");
  EXPECT_EQ(CheckPathComponent("..", "camera").message(),
            "camera '..': not a plain file name (a relative folder reference)");
  EXPECT_EQ(CheckPathComponent(".", "camera").message(),
            "camera '.': not a plain file name (a relative folder reference)");
  EXPECT_EQ(CheckPathComponent("../x", "scenario name").message(),
            "scenario name '../x': not a plain file name (contains a path separator)");
  EXPECT_EQ(CheckPathComponent("/abs", "scenario name").message(),
            "scenario name '/abs': not a plain file name (contains a path separator)");
  EXPECT_EQ(CheckPathComponent("a\\b", "camera").message(),
            "camera 'a\\b': not a plain file name (contains a path separator)");
  EXPECT_FALSE(CheckPathComponent(std::string("a\0b", 3), "camera").ok());
}

TEST(ContainedPathTest, RelativePathsInsidePass) {
  for (const char* path : {"mesh.bin", "sub/mesh.bin", "./mesh.bin", "a..b/c"}) {
    EXPECT_TRUE(CheckRelativePathInside(path, "uri").ok()) << path;
  }
}

TEST(ContainedPathTest, PathsLeavingTheFolderAreRefused) {
  EXPECT_EQ(CheckRelativePathInside("", "uri").message(), "uri: empty path");
  EXPECT_EQ(CheckRelativePathInside("../../../etc/passwd", "uri").message(),
            "uri '../../../etc/passwd': leaves its folder (a '..' component)");
  EXPECT_EQ(CheckRelativePathInside("sub/../../x", "uri").message(),
            "uri 'sub/../../x': leaves its folder (a '..' component)");
  EXPECT_EQ(CheckRelativePathInside("/etc/passwd", "uri").message(),
            "uri '/etc/passwd': leaves its folder (an absolute path)");
  EXPECT_EQ(CheckRelativePathInside("..\\x", "uri").message(),
            "uri '..\\x': leaves its folder (contains a backslash)");
}

}  // namespace
}  // namespace sfsat
