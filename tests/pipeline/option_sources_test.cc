// Config files, --set settings and their order (apps/pipeline/option_sources.h):
// types, nested keys, unknown and duplicate keys, bad values, with messages that
// name the file or flag and the key.
#include "apps/pipeline/option_sources.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tracker/track/tracker_options.h"

namespace sfsat {
namespace {

using json = nlohmann::json;

bool Has(const std::string& message, const std::string& part) {
  return message.find(part) != std::string::npos;
}

class OptionSourcesTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/option_sources";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  // The message of applying a config file of this text to TrackerOptions.
  std::string FileError(const std::string& name, const std::string& text) {
    OptionSources sources;
    sources.config_file = Write(name, text);
    TrackerOptions o;
    return ApplyOptionSources(sources, &o).message();
  }
};

TEST_F(OptionSourcesTest, YamlTypesAndNestedKeys) {
  const StatusOr<json> j = ParseConfigText(
      "alignment:\n"
      "  tau: 0.02\n"
      "  use_color: false\n"
      "  solver: ceres_dense\n"
      "remedy: {attempts: 5, seed: 3}\n"
      "priors:\n"
      "  hinge_limits_deg: {left_knee: [-150, 5]}\n"
      "initialisation:\n"
      "  state: [0, 0.5, -1]\n"
      "quoted: \"true\"\n"
      "nothing: ~\n",
      "run.yaml");
  ASSERT_TRUE(j.ok()) << j.message();
  EXPECT_EQ((*j)["alignment"]["tau"], 0.02);
  EXPECT_EQ((*j)["alignment"]["use_color"], false);
  EXPECT_EQ((*j)["alignment"]["solver"], "ceres_dense");
  EXPECT_EQ((*j)["remedy"]["attempts"], 5);
  EXPECT_TRUE((*j)["remedy"]["attempts"].is_number_integer());
  EXPECT_EQ((*j)["priors"]["hinge_limits_deg"]["left_knee"], json::array({-150, 5}));
  EXPECT_EQ((*j)["initialisation"]["state"], json::array({0, 0.5, -1}));
  EXPECT_EQ((*j)["quoted"], "true");  // quoted: a string
  EXPECT_TRUE((*j)["nothing"].is_null());
}

TEST_F(OptionSourcesTest, ConfigFileSetsTrackerOptions) {
  OptionSources sources;
  sources.config_file = Write("good.yaml",
                              "alignment:\n  tau: 0.02\n  solver: ceres_dense\n"
                              "remedy:\n  attempts: 5\n"
                              "sfs:\n  hull:\n    voxel_size_m: 0.02\n");
  TrackerOptions o;
  ASSERT_TRUE(ApplyOptionSources(sources, &o).ok());
  EXPECT_DOUBLE_EQ(o.alignment.tau, 0.02);
  EXPECT_EQ(o.alignment.solver, AlignmentSolver::kCeresDense);
  EXPECT_EQ(o.remedy.attempts, 5);
  EXPECT_DOUBLE_EQ(o.sfs.hull.voxel_size_m, 0.02);
  EXPECT_EQ(o.sfs.edges.boundary_step_px, 4);  // not given: the default

  OptionSources json_sources;
  json_sources.config_file = Write("good.json", "{\"backward\": {\"max_csps\": 10}}");
  TrackerOptions p;
  ASSERT_TRUE(ApplyOptionSources(json_sources, &p).ok());
  EXPECT_EQ(p.backward.max_csps, 10);

  OptionSources empty;
  empty.config_file = Write("empty.yaml", "\n");
  TrackerOptions q;
  EXPECT_TRUE(ApplyOptionSources(empty, &q).ok());
}

TEST_F(OptionSourcesTest, ConfigFileErrorsNameTheFileAndTheKey) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/option_sources/";
  EXPECT_TRUE(Has(FileError("unknown.yaml", "alignment:\n  taux: 1\n"),
                  dir + "unknown.yaml: alignment.taux: unknown option"));
  EXPECT_TRUE(Has(FileError("type.yaml", "alignment:\n  tau: big\n"),
                  dir + "type.yaml: alignment.tau: expected a number, got \"big\""));
  EXPECT_TRUE(Has(FileError("int.yaml", "remedy:\n  attempts: 2.5\n"),
                  "remedy.attempts: expected an integer, got 2.5"));
  EXPECT_TRUE(Has(FileError("bool.yaml", "hierarchy:\n  enabled: yes\n"),
                  "hierarchy.enabled: expected a boolean, got \"yes\""));
  EXPECT_TRUE(Has(FileError("enum.yaml", "prediction: psychic\n"),
                  "prediction: expected \"previous\" or \"constant_velocity\", got \"psychic\""));
  EXPECT_TRUE(
      Has(FileError("group.yaml", "remedy: 3\n"), "remedy: expected an object, got a number"));
  EXPECT_TRUE(Has(FileError("range.yaml", "alignment:\n  max_lm_iterations: 0\n"),
                  "alignment.max_lm_iterations: expected >= 1"));
  EXPECT_TRUE(Has(FileError("dup.yaml", "alignment:\n  tau: 1\n  use_color: true\n  tau: 2\n"),
                  dir + "dup.yaml:4: key 'alignment.tau' is given twice (first at line 2)"));
  EXPECT_TRUE(Has(FileError("dup.json", "{\"remedy\": {\"seed\": 1, \"seed\": 2}}"),
                  dir + "dup.json: key 'remedy.seed' is given twice"));
  EXPECT_TRUE(Has(FileError("broken.json", "{\"remedy\": {\"seed\": 1,}}"),
                  dir + "broken.json: malformed JSON: parse error at line 1"));
  EXPECT_TRUE(Has(FileError("broken.yaml", "alignment: [1, 2\nremedy: 3\n"),
                  dir + "broken.yaml:2: not valid YAML"));
  EXPECT_TRUE(
      Has(FileError("list.yaml", "- alignment\n"), "list.yaml: expected a mapping of option keys"));
  OptionSources missing;
  missing.config_file = dir + "no_such.yaml";
  TrackerOptions o;
  EXPECT_TRUE(Has(ApplyOptionSources(missing, &o).message(),
                  dir + "no_such.yaml: cannot open the config file"));
}

// Nine levels of aliases, each a list of nine of the level before: 9^9 (about
// 3.9e8) values once expanded, from a file of a few hundred bytes.
std::string BillionLaughs() {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 9; ++level) {
    const std::string previous = "*a" + std::to_string(level - 1);
    text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 9; ++k) text += (k > 0 ? ", " : "") + previous;
    text += "]\n";
  }
  return text;
}

TEST(ConfigLimitsTest, YamlAliasExpansionIsBounded) {
  const StatusOr<json> j = ParseConfigText(BillionLaughs(), "laughs.yaml");
  ASSERT_FALSE(j.ok());
  EXPECT_TRUE(Has(j.message(), "laughs.yaml:"));
  EXPECT_TRUE(Has(j.message(), "more than 1000000 values once aliases are expanded"))
      << j.message();
}

TEST(ConfigLimitsTest, YamlNestingIsBounded) {
  std::string text = "alignment: ";
  for (int i = 0; i < 100; ++i) text += "[";
  for (int i = 0; i < 100; ++i) text += "]";
  const StatusOr<json> j = ParseConfigText(text + "\n", "deep.yaml");
  ASSERT_FALSE(j.ok());
  EXPECT_TRUE(Has(j.message(), "deep.yaml:1: 'alignment[0][0]"));
  EXPECT_TRUE(Has(j.message(), "is nested deeper than 64 levels")) << j.message();
}

TEST(ConfigLimitsTest, YamlNestingBeyondTheParsersLimitIsNamed) {
  const std::string text =
      "alignment: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  const StatusOr<json> j = ParseConfigText(text, "deeper.yaml");
  ASSERT_FALSE(j.ok());
  EXPECT_TRUE(Has(j.message(), "deeper.yaml:1: not valid YAML: nested deeper than "))
      << j.message();
  EXPECT_TRUE(Has(j.message(), " levels")) << j.message();
}

TEST(ConfigLimitsTest, JsonNestingIsBounded) {
  const std::string text =
      "{\"alignment\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  const StatusOr<json> j = ParseConfigText(text, "deep.json");
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.message(), "deep.json: JSON nested deeper than 256 levels");
}

TEST(ParseSettingTest, DottedKeysAndValues) {
  const auto parse = [](const std::string& s) {
    const StatusOr<json> j = ParseSetting(s);
    EXPECT_TRUE(j.ok()) << j.message();
    return j.ok() ? *j : json();
  };
  EXPECT_EQ(parse("alignment.tau=0.1"), json({{"alignment", {{"tau", 0.1}}}}));
  EXPECT_EQ(parse("a.b.c=true"), json({{"a", {{"b", {{"c", true}}}}}}));
  EXPECT_EQ(parse("prediction=previous"), json({{"prediction", "previous"}}));
  EXPECT_EQ(parse("s=[1,2]"), json({{"s", {1, 2}}}));
  EXPECT_EQ(parse("s=null"), json({{"s", nullptr}}));
  EXPECT_EQ(parse("s=a=b"), json({{"s", "a=b"}}));
  EXPECT_TRUE(
      Has(ParseSetting("alignment.tau").message(), "--set alignment.tau: expected KEY=VALUE"));
  EXPECT_TRUE(Has(ParseSetting("=1").message(), "--set =1: expected KEY=VALUE"));
  EXPECT_TRUE(Has(ParseSetting("a..b=1").message(), "--set a..b=1: empty part in the key"));
  EXPECT_TRUE(Has(ParseSetting("a.=1").message(), "--set a.=1: empty part in the key"));
  EXPECT_TRUE(Has(ParseSetting(".a=1").message(), "--set .a=1: empty part in the key"));
}

TEST(ApplyOptionSourcesTest, LaterSourcesOverrideEarlierOnes) {
  OptionSources sources;
  sources.flags = {{"alignment", {{"tau", 0.3}, {"use_color", false}}}};
  sources.settings = {"alignment.tau=0.4", "remedy.collisions.min_points=3"};
  TrackerOptions o;
  ASSERT_TRUE(ApplyOptionSources(sources, &o).ok());
  EXPECT_DOUBLE_EQ(o.alignment.tau, 0.4);
  EXPECT_FALSE(o.alignment.use_color);
  EXPECT_EQ(o.remedy.collisions.min_points, 3);
}

TEST(ApplyOptionSourcesTest, SettingErrorsNameTheSetting) {
  const auto error = [](std::vector<std::string> settings) {
    OptionSources sources;
    sources.settings = std::move(settings);
    TrackerOptions o;
    return ApplyOptionSources(sources, &o).message();
  };
  EXPECT_TRUE(Has(error({"alignment.use_bakward=false"}),
                  "--set alignment.use_bakward=false: alignment.use_bakward: unknown option"));
  EXPECT_TRUE(Has(error({"alignment.tau=big"}),
                  "--set alignment.tau=big: alignment.tau: expected a number, got \"big\""));
  EXPECT_TRUE(Has(error({"alignment.tau=0.1", "alignment.tau=0.2"}),
                  "--set alignment.tau=0.2: alignment.tau is already set by --set "
                  "alignment.tau=0.1"));
  EXPECT_TRUE(Has(error({"priors.hinge_limits_deg={}", "priors.hinge_limits_deg.left_knee=1"}),
                  "is already set by --set priors.hinge_limits_deg={}"));
  EXPECT_TRUE(Has(error({"alignment=1"}), "--set alignment=1: alignment: expected an object"));
  // Ranges are checked once every source is applied.
  EXPECT_TRUE(Has(error({"alignment.use_forward=false", "alignment.use_backward=false"}),
                  "alignment.use_forward, use_backward: at least one term must be on"));
  EXPECT_TRUE(error({"alignment.use_forward=false"}).empty());
}

}  // namespace
}  // namespace sfsat
