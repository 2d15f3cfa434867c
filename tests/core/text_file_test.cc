#include "core/io/text_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/io/bvh.h"
#include "core/io/json_fields.h"
#include "core/io/ply.h"
#include "core/model/articulated_model_io.h"
#include "core/sequence/sequence.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

std::string TestDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/text_file_test/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(TextFileTest, RegularFileIsAccepted) {
  const std::string path = TestDir("regular") + "/a.txt";
  ASSERT_TRUE(WriteTextFile(path, "abc").ok());
  EXPECT_TRUE(CheckRegularFile(path).ok());
  EXPECT_TRUE(CheckNotSpecialFile(path).ok());
  EXPECT_TRUE(IsRegularFile(path));
  auto text = ReadTextFile(path);
  ASSERT_TRUE(text.ok()) << text.message();
  EXPECT_EQ(*text, "abc");
}

TEST(TextFileTest, MissingFileIsNamed) {
  const std::string path = TestDir("missing") + "/none.txt";
  EXPECT_EQ(CheckRegularFile(path).message(), path + ": not found (no such file)");
  EXPECT_TRUE(CheckNotSpecialFile(path).ok());  // the reader's own "cannot open" follows
  EXPECT_FALSE(IsRegularFile(path));
}

TEST(TextFileTest, DirectoryIsRefused) {
  const std::string dir = TestDir("directory");
  EXPECT_EQ(CheckRegularFile(dir).message(), dir + ": is a directory, expected a file");
  EXPECT_EQ(ReadTextFile(dir).message(), dir + ": is a directory, expected a file");
  EXPECT_TRUE(IsDirectory(dir));
}

// A file where a folder is expected is named as a file, not as missing.
TEST(TextFileTest, CheckFolderSaysWhatThePathIs) {
  const std::string dir = TestDir("folder");
  EXPECT_TRUE(CheckFolder(dir, "model").ok());
  ASSERT_TRUE(WriteTextFile(dir + "/m.json", "{}").ok());
  EXPECT_EQ(CheckFolder(dir + "/m.json", "model").message(),
            dir + "/m.json: is a file, expected a model folder");
  EXPECT_EQ(CheckFolder(dir + "/none", "sequence").message(),
            dir + "/none: not found (expected a sequence folder)");
  EXPECT_EQ(CheckFolder("/dev/zero", "track").message(),
            "/dev/zero: not a folder, expected a track folder");
  EXPECT_EQ(SequenceReader::Open(dir + "/m.json").message(),
            dir + "/m.json: is a file, expected a sequence folder");
  EXPECT_EQ(ReadArticulatedModel(dir + "/m.json").message(),
            dir + "/m.json: is a file, expected a model folder");
}

TEST(TextFileTest, DeviceIsRefused) {
  EXPECT_EQ(ReadTextFile("/dev/zero").message(), "/dev/zero: is a device, expected a regular file");
  EXPECT_EQ(ReadBvh("/dev/zero").status().message(),
            "/dev/zero: is a device, expected a regular file");
  EXPECT_EQ(ReadPly("/dev/zero").status().message(),
            "/dev/zero: is a device, expected a regular file");
}

TEST(TextFileTest, SymbolicLinkLoopIsRefusedWithoutThrowing) {
  const std::string dir = TestDir("loop");
  fs::create_symlink(dir + "/b", dir + "/a");
  fs::create_symlink(dir + "/a", dir + "/b");
  const std::string expected = dir + "/a: cannot access (Too many levels of symbolic links)";
  EXPECT_EQ(CheckRegularFile(dir + "/a").message(), expected);
  EXPECT_EQ(CheckNotSpecialFile(dir + "/a").message(), expected);
  EXPECT_FALSE(IsRegularFile(dir + "/a"));
  EXPECT_FALSE(IsDirectory(dir + "/a"));
  EXPECT_EQ(ReadBvh(dir + "/a").status().message(), expected);
  EXPECT_EQ(ReadJsonFile(dir + "/a").status().message(), expected);
}

TEST(JsonTextTest, BytesThatAreNotUtf8BecomeReplacementCharacters) {
  const nlohmann::json j = {{"name", "bad\xff"}, {"ok", "caf\xc3\xa9"}};
  EXPECT_EQ(JsonText(j, -1), "{\"name\":\"bad\xef\xbf\xbd\",\"ok\":\"caf\xc3\xa9\"}");
  EXPECT_EQ(JsonText(j), "{\n  \"name\": \"bad\xef\xbf\xbd\",\n  \"ok\": \"caf\xc3\xa9\"\n}");
  EXPECT_TRUE(nlohmann::json::parse(JsonText(j)).is_object());
}

}  // namespace
}  // namespace sfsat
