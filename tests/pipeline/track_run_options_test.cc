// The tracker options of a `sfsat track` run (apps/pipeline/track_sequence.h):
// shorthand flags as keys, the order of the sources, and the --init state
// (apps/pipeline/initial_state.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps/pipeline/initial_state.h"
#include "apps/pipeline/track_sequence.h"

namespace sfsat {
namespace {

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/track_run_options";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(TrackShorthandKeysTest, EveryFlagSetsItsKeys) {
  EXPECT_TRUE(TrackShorthandKeys(TrackShorthandFlags()).empty());
  TrackShorthandFlags f;
  f.no_backward = f.no_color = true;
  f.tau = 0.25;
  f.all_at_once = f.no_remedy = true;
  f.joint_limits = f.velocity_limits = f.ground_contact = true;
  f.threads = 3;
  TrackRunOptions run;
  run.options.flags = TrackShorthandKeys(f);
  const StatusOr<TrackerOptions> o = TrackerOptionsOfRun(run);
  ASSERT_TRUE(o.ok()) << o.message();
  EXPECT_FALSE(o->alignment.use_backward);
  EXPECT_TRUE(o->alignment.use_forward);
  EXPECT_FALSE(o->alignment.use_color);
  EXPECT_DOUBLE_EQ(o->alignment.tau, 0.25);
  EXPECT_FALSE(o->hierarchy.enabled);
  EXPECT_FALSE(o->remedy.enabled);
  EXPECT_TRUE(o->priors.joint_limits);
  EXPECT_TRUE(o->priors.angular_velocity_limits);
  EXPECT_TRUE(o->priors.foot_ground_contact);
  EXPECT_EQ(o->parallelism.num_threads, 3);
  EXPECT_EQ(o->alignment.num_threads, 3);
  EXPECT_EQ(o->sfs.prepare.num_threads, 3);
  EXPECT_EQ(o->sfs.hull.num_threads, 3);
  EXPECT_EQ(o->sfs.edges.num_threads, 3);
  EXPECT_EQ(o->sfs.csps.num_threads, 3);

  TrackShorthandFlags forward;
  forward.no_forward = forward.no_silhouette = true;
  run.options.flags = TrackShorthandKeys(forward);
  const StatusOr<TrackerOptions> p = TrackerOptionsOfRun(run);
  ASSERT_TRUE(p.ok()) << p.message();
  EXPECT_FALSE(p->alignment.use_forward);
  EXPECT_FALSE(p->alignment.use_silhouette);
}

TEST(TrackerOptionsOfRunTest, FileThenFlagsThenSettingsThenInit) {
  TrackRunOptions run;
  run.options.config_file = WriteFile("run.yaml",
                                      "alignment:\n  tau: 0.1\n  max_lm_iterations: 7\n"
                                      "initialisation:\n  state: [9, 9]\n");
  run.options.flags = {{"alignment", {{"tau", 0.2}}}};
  run.options.settings = {"alignment.max_lm_iterations=8"};
  run.init_file = WriteFile("init.csv", "frame,a,b,c\n0,0.5,1.5,-2\n1,7,7,7\n");
  const StatusOr<TrackerOptions> o = TrackerOptionsOfRun(run);
  ASSERT_TRUE(o.ok()) << o.message();
  EXPECT_DOUBLE_EQ(o->alignment.tau, 0.2);
  EXPECT_EQ(o->alignment.max_lm_iterations, 8);
  ASSERT_TRUE(o->initialisation.state.has_value());
  EXPECT_EQ(*o->initialisation.state, (std::vector<double>{0.5, 1.5, -2}));

  run.options.settings = {"alignment.tau=-1"};
  EXPECT_NE(TrackerOptionsOfRun(run).message().find(
                "tracker options: alignment.tau: expected a number >= 0"),
            std::string::npos);
}

TEST(ReadInitialStateTest, StateCsvOrOneRow) {
  const StatusOr<std::vector<double>> csv =
      ReadInitialState(WriteFile("state.csv", "frame,x,y\r\n4,1e-3,-2\r\n5,0,0\r\n"));
  ASSERT_TRUE(csv.ok()) << csv.message();
  EXPECT_EQ(*csv, (std::vector<double>{1e-3, -2}));
  const StatusOr<std::vector<double>> row = ReadInitialState(WriteFile("row.csv", "\n1,2.5,3\n"));
  ASSERT_TRUE(row.ok()) << row.message();
  EXPECT_EQ(*row, (std::vector<double>{1, 2.5, 3}));
}

TEST(ReadInitialStateTest, ErrorsNameTheFileRowAndColumn) {
  const std::string bad = WriteFile("bad.csv", "frame,x,y\n0,1,zz\n");
  EXPECT_EQ(ReadInitialState(bad).message(), bad + ":2:3: expected a number, got 'zz'");
  const std::string tail = WriteFile("tail.csv", "1,2x\n");
  EXPECT_EQ(ReadInitialState(tail).message(), tail + ":1:2: expected a number, got '2x'");
  const std::string nan = WriteFile("nan.csv", "frame,x,y\n0,1,nan\n");
  EXPECT_EQ(
      ReadInitialState(nan).message(),
      nan + ":2:3: the initial state holds a non-finite value 'nan'; expected a finite number");
  const std::string header = WriteFile("header.csv", "frame,x\n");
  EXPECT_EQ(ReadInitialState(header).message(),
            header + ":2: expected a state row after the header");
  const std::string empty = WriteFile("empty.csv", "\n\n");
  EXPECT_EQ(ReadInitialState(empty).message(), empty + ": empty file, expected a state row");
  EXPECT_NE(ReadInitialState(empty + ".none").message().find("cannot open the initial state"),
            std::string::npos);
}

}  // namespace
}  // namespace sfsat
