// Output folders written as a whole (core/io/output_folder.h): staging and
// replacement, the marker, refusals of targets that overlap an input or hold
// something else, and the messages readers give for incomplete folders.
#include "core/io/output_folder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace sfsat {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string TestDir(const std::string& name) {
  const fs::path dir = fs::path(SFSAT_TEST_TMP_DIR) / "output_folder_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return fs::canonical(dir).string();
}

OutputFolderOptions Kind(const std::string& kind, bool force = false) {
  OutputFolderOptions options;
  options.kind = kind;
  options.force = force;
  return options;
}

void WriteFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// Prepares target, writes the given files into the staging folder, commits.
Status WriteOutput(const std::string& target, const std::vector<std::string>& files,
                   const OutputFolderOptions& options = Kind("test")) {
  auto folder = OutputFolder::Prepare(target, options);
  if (!folder.ok()) return folder.status();
  for (const std::string& file : files) WriteFile(fs::path(folder->path()) / file, file);
  return folder->Commit();
}

TEST(OutputFolderTest, WritesIntoStagingAndRenamesOnCommit) {
  const std::string base = TestDir("commit");
  const std::string target = base + "/out";
  auto folder = OutputFolder::Prepare(target, Kind("test"));
  ASSERT_TRUE(folder.ok()) << folder.message();
  EXPECT_EQ(folder->path(), base + "/out.partial-" + std::to_string(getpid()));
  EXPECT_TRUE(fs::is_directory(folder->path()));
  EXPECT_FALSE(fs::exists(target));
  WriteFile(fs::path(folder->path()) / "b" / "two.txt", "2");
  WriteFile(fs::path(folder->path()) / "one.txt", "1");
  ASSERT_TRUE(folder->Commit().ok());
  EXPECT_FALSE(fs::exists(folder->path()));
  EXPECT_TRUE(CheckCompleteOutput(target, "test").ok());
  const nlohmann::json marker =
      nlohmann::json::parse(std::ifstream(fs::path(target) / kOutputMarkerFile));
  EXPECT_EQ(marker["format"], "sfsat-output");
  EXPECT_EQ(marker["kind"], "test");
  EXPECT_EQ(marker["complete"], true);
  EXPECT_EQ(marker["files"], nlohmann::json({"b/two.txt", "one.txt"}));
}

TEST(OutputFolderTest, ReRunReplacesTheWholeFolder) {
  const std::string target = TestDir("rerun") + "/out";
  ASSERT_TRUE(WriteOutput(target, {"a.txt", "old/stale.txt"}).ok());
  ASSERT_TRUE(WriteOutput(target, {"a.txt"}).ok());
  EXPECT_TRUE(fs::exists(fs::path(target) / "a.txt"));
  EXPECT_FALSE(fs::exists(fs::path(target) / "old"));
  // Nothing is left beside the target.
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(fs::path(target).parent_path()))
    ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(OutputFolderTest, LeftoversOfInterruptedRunsAreReportedThenRemoved) {
  const std::string base = TestDir("interrupted");
  const std::string target = base + "/out";
  WriteFile(fs::path(base) / "out.partial-4242" / "images" / "000000.png", "trunc");
  EXPECT_EQ(CheckNotInterrupted(target, "sequence").message(),
            target + ": incomplete sequence (its writer was interrupted and left " + base +
                "/out.partial-4242); run the command again");
  EXPECT_THAT(CheckCompleteOutput(target, "model").message(), HasSubstr(": incomplete model"));
  // A folder whose name only starts like the target's is not a leftover.
  WriteFile(fs::path(base) / "outer" / "x.txt", "x");
  ASSERT_TRUE(WriteOutput(target, {"a.txt"}).ok());
  EXPECT_FALSE(fs::exists(fs::path(base) / "out.partial-4242"));
  EXPECT_TRUE(fs::exists(fs::path(base) / "outer" / "x.txt"));
  EXPECT_TRUE(CheckNotInterrupted(target, "sequence").ok());
}

TEST(OutputFolderTest, ReadersRefuseUnmarkedFolders) {
  const std::string dir = TestDir("unmarked");
  WriteFile(fs::path(dir) / "model.json", "{}");
  EXPECT_EQ(CheckCompleteOutput(dir, "model").message(),
            dir +
                ": incomplete model folder (no valid sfsat_output.json: its writer did not "
                "finish); write it again");
  WriteFile(fs::path(dir) / kOutputMarkerFile,
            R"({"format": "sfsat-output", "kind": "model", "complete": false})");
  EXPECT_EQ(CheckCompleteOutput(dir, "model").message(),
            dir +
                ": incomplete model folder (sfsat_output.json does not say complete); write "
                "it again");
  WriteFile(fs::path(dir) / kOutputMarkerFile,
            R"({"format": "sfsat-output", "kind": "model", "complete": "yes"})");
  EXPECT_THAT(CheckCompleteOutput(dir, "model").message(), HasSubstr("does not say complete"));
  WriteFile(fs::path(dir) / kOutputMarkerFile, R"({"format": "sfsat-output", "kind": )");
  EXPECT_THAT(CheckCompleteOutput(dir, "model").message(),
              HasSubstr(": incomplete model folder (no valid sfsat_output.json"));
  WriteFile(fs::path(dir) / kOutputMarkerFile, R"({"format": "other", "kind": "model"})");
  EXPECT_THAT(CheckCompleteOutput(dir, "model").message(),
              HasSubstr(": incomplete model folder (no valid sfsat_output.json"));
  ASSERT_TRUE(WriteOutputMarker(dir, "track").ok());
  EXPECT_EQ(CheckCompleteOutput(dir, "model").message(),
            dir + ": holds an sfsat track output, expected a model");
}

TEST(OutputFolderTest, RefusesTargetsOverlappingAnInput) {
  const std::string base = TestDir("inputs");
  const std::string input = base + "/seq";
  WriteFile(fs::path(input) / "sequence.json", "{}");
  const OutputFolderOptions options{.kind = "model", .inputs = {input}};
  EXPECT_EQ(
      CheckOutputTarget(input, options).message(),
      input + ": the output is or lies inside the input " + input + "; write the output elsewhere");
  // Other spellings of the same folder are recognised.
  EXPECT_THAT(CheckOutputTarget(base + "/./seq/", options).message(),
              HasSubstr("is or lies inside the input"));
  EXPECT_THAT(CheckOutputTarget(input + "/../seq/model", options).message(),
              HasSubstr("is or lies inside the input"));
  EXPECT_EQ(CheckOutputTarget(base, options).message(),
            base + ": the output contains the input " + input + "; write the output elsewhere");
  // force does not lift these: replacing the target would destroy the input.
  EXPECT_FALSE(CheckOutputTarget(input, {.kind = "model", .inputs = {input}, .force = true}).ok());
  EXPECT_TRUE(CheckOutputTarget(base + "/seq_model", options).ok());
  // A symbolic link to the input is the input.
  fs::create_directory_symlink(input, base + "/link");
  EXPECT_THAT(CheckOutputTarget(base + "/link", options).message(),
              HasSubstr("is or lies inside the input"));
}

// A single output file is checked the same way.
TEST(OutputFolderTest, OutputFilesStayOutsideTheInputs) {
  const std::string base = TestDir("files");
  EXPECT_EQ(CheckOutsideInputs(base + "/seq/eval.json", {base + "/track", base + "/seq"}).message(),
            base + "/seq/eval.json: the output is or lies inside the input " + base +
                "/seq; write the output elsewhere");
  EXPECT_TRUE(CheckOutsideInputs(base + "/track/eval.json", {base + "/seq", ""}).ok());
}

TEST(OutputFolderTest, RefusesANonEmptyFolderOfSomethingElseUnlessForced) {
  const std::string base = TestDir("foreign");
  const std::string target = base + "/out";
  WriteFile(fs::path(target) / "notes.txt", "mine");
  EXPECT_EQ(CheckOutputTarget(target, Kind("track")).message(),
            target +
                ": folder is not empty and is not an sfsat output (no sfsat_output.json), not a "
                "track output; pass --force to replace it");
  ASSERT_TRUE(WriteOutputMarker(target, "model").ok());
  EXPECT_EQ(CheckOutputTarget(target, Kind("track")).message(),
            target +
                ": folder is not empty and is an sfsat model output, not a track output; pass "
                "--force to replace it");
  EXPECT_TRUE(CheckOutputTarget(target, Kind("model")).ok());
  ASSERT_TRUE(WriteOutput(target, {"state.csv"}, Kind("track", true)).ok());
  EXPECT_FALSE(fs::exists(fs::path(target) / "notes.txt"));
  // A file where the folder should be, an empty path and the root.
  WriteFile(fs::path(base) / "file", "x");
  EXPECT_EQ(CheckOutputTarget(base + "/file", Kind("track", true)).message(),
            base + "/file: exists and is not a folder");
  EXPECT_EQ(CheckOutputTarget("", Kind("track")).message(), "empty output folder path");
  EXPECT_EQ(CheckOutputTarget("/", Kind("track", true)).message(),
            "/: cannot write an output over the root folder");
  // Never over the current folder or one above it, even with force.
  EXPECT_EQ(CheckOutputTarget(".", Kind("track", true)).message(),
            ".: the output folder contains the current folder; write the output elsewhere");
  EXPECT_FALSE(CheckOutputTarget("..", Kind("track", true)).ok());
  // An empty folder is taken as it is.
  fs::create_directories(base + "/empty");
  EXPECT_TRUE(CheckOutputTarget(base + "/empty", Kind("track")).ok());
}

TEST(OutputFolderTest, JsonOutputFolderHoldsTheFileAndTheMarker) {
  const std::string target = TestDir("json") + "/eval";
  ASSERT_TRUE(WriteJsonOutputFolder(target, Kind("eval"), "metrics.json", {{"iou", 0.5}}).ok());
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(target + "/metrics.json"))["iou"], 0.5);
  EXPECT_TRUE(CheckCompleteOutput(target, "eval").ok());
}

}  // namespace
}  // namespace sfsat
