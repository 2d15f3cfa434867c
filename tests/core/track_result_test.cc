#include "core/track/track_result.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/geometry/rotation.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

std::string TestDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/track_result_test/" + name;
  fs::remove_all(dir);
  return dir;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// The default 9-part body with arbitrary joint centres and hinge axes, two end sites
// and `num_frames` frames of random values (awkward doubles on purpose).
TrackResult MakeResult(int num_frames) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n;
  ArticulatedModel model = DefaultBodyModelStructure();
  for (ModelJoint& joint : model.joints) {
    joint.position_in_reference_m = Eigen::Vector3d(n(rng), n(rng), n(rng));
    if (joint.type == JointType::kHinge) {
      joint.hinge_axis_in_reference = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    }
  }
  model.end_sites.push_back({"left_wrist", 3, Eigen::Vector3d(0.1, 1.0 / 3.0, 1.5)});
  model.end_sites.push_back({"head", 1, Eigen::Vector3d(0, 0, 1.75)});
  model.torso_pivot_in_reference_m = Eigen::Vector3d(0.01, -0.02, 0.95);
  model.provenance = {{"builder", "oracle"}, {"frame", 0}, {"spacing_m", 0.005}};
  TrackResult result = TrackResultForModel(model, "out/model", "out/kick");
  result.options = {{"lm_max_iterations", 50}, {"use_backward", true}};
  for (int f = 0; f < num_frames; ++f) {
    TrackFrameRecord record;
    record.frame = 3 + 2 * f;
    for (int k = 0; k < result.NumDof(); ++k) record.state.push_back(n(rng) * 1e-3 / 7.0);
    for (size_t p = 0; p < result.parts.size(); ++p) {
      record.part_motions.push_back(
          Rigid3d(Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized(),
                  Eigen::Vector3d(n(rng), n(rng), n(rng))));
    }
    for (size_t k = 0; k < result.PositionRoles().size(); ++k) {
      record.joint_positions.push_back(Eigen::Vector3d(n(rng), n(rng), n(rng)));
    }
    record.status = f == 1 ? TrackFrameStatus::kReinitialised
                           : (f == 2 ? TrackFrameStatus::kFailed : TrackFrameStatus::kOk);
    if (f == 1) record.collisions = {"left_lower_arm-torso", "right_shin-left_shin"};
    record.initial_cost = std::abs(n(rng)) * 1e5;
    record.final_cost = std::abs(n(rng)) * 1e-9;
    record.lm_iterations = 7 + f;
    record.outer_iterations = 2;
    record.num_csps = 5000 + f;
    record.num_forward_residuals = 40000;
    record.num_backward_residuals = 1234;
    record.prepare_ms = 0.1 + f;
    record.sfs_ms = 20.0 / 3.0;
    record.align_ms = 61.7;
    record.total_ms = 85.0 + f;
    result.frames.push_back(record);
  }
  return result;
}

TEST(TrackResultTest, ColumnNamesAndRoles) {
  const TrackResult result = MakeResult(1);
  const std::vector<std::string> names = result.StateColumnNames();
  ASSERT_EQ(names.size(), 22u);
  EXPECT_EQ(names[0], "torso_aa_x_rad");
  EXPECT_EQ(names[5], "torso_t_z_m");
  EXPECT_EQ(names[6], "left_shoulder_aa_x_rad");
  EXPECT_EQ(names[9], "left_elbow_angle_rad");
  const std::vector<std::string> roles = result.PositionRoles();
  ASSERT_EQ(roles.size(), 10u);
  EXPECT_EQ(roles[0], "left_shoulder");
  EXPECT_EQ(roles[8], "left_wrist");
  EXPECT_EQ(result.FindPositionRole("head"), 9);
  EXPECT_EQ(result.FindPositionRole("nose"), -1);
  EXPECT_EQ(std::string(TrackFrameStatusName(TrackFrameStatus::kReinitialised)), "reinitialised");
}

TEST(TrackResultTest, RoundTripIsBitExact) {
  const std::string dir = TestDir("round_trip");
  const TrackResult written = MakeResult(4);
  ASSERT_TRUE(WriteTrackResult(dir, written).ok());
  for (const char* file : {"track.json", "config.json", "state.csv", "part_motions.csv",
                           "joint_positions.csv", "frames.csv"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + file)) << file;
  }
  EXPECT_FALSE(fs::exists(dir + "/track.json.tmp"));
  const StatusOr<TrackResult> read = ReadTrackResult(dir);
  ASSERT_TRUE(read.ok()) << read.message();
  const TrackResult& r = *read;
  EXPECT_EQ(r.model_dir, written.model_dir);
  EXPECT_EQ(r.sequence_dir, written.sequence_dir);
  EXPECT_EQ(r.model_provenance, written.model_provenance);
  EXPECT_EQ(r.options, written.options);
  ASSERT_EQ(r.parts.size(), written.parts.size());
  for (size_t i = 0; i < r.parts.size(); ++i) {
    EXPECT_EQ(r.parts[i].id, written.parts[i].id);
    EXPECT_EQ(r.parts[i].name, written.parts[i].name);
    EXPECT_EQ(r.parts[i].parent_id, written.parts[i].parent_id);
  }
  ASSERT_EQ(r.joints.size(), written.joints.size());
  for (size_t i = 0; i < r.joints.size(); ++i) {
    EXPECT_EQ(r.joints[i].role, written.joints[i].role);
    EXPECT_EQ(r.joints[i].type, written.joints[i].type);
    EXPECT_EQ(r.joints[i].child_part_id, written.joints[i].child_part_id);
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(SameBits(r.joints[i].position_in_reference_m[k],
                           written.joints[i].position_in_reference_m[k]));
      EXPECT_TRUE(SameBits(r.joints[i].hinge_axis_in_reference[k],
                           written.joints[i].hinge_axis_in_reference[k]));
    }
  }
  ASSERT_EQ(r.end_sites.size(), 2u);
  EXPECT_EQ(r.end_sites[0].role, "left_wrist");
  EXPECT_TRUE(SameBits(r.end_sites[0].position_in_reference_m.y(), 1.0 / 3.0));
  EXPECT_EQ(r.torso_pivot_in_reference_m, written.torso_pivot_in_reference_m);
  ASSERT_EQ(r.dof_layout.size(), written.dof_layout.size());
  ASSERT_EQ(r.frames.size(), written.frames.size());
  for (size_t f = 0; f < r.frames.size(); ++f) {
    const TrackFrameRecord& a = r.frames[f];
    const TrackFrameRecord& b = written.frames[f];
    EXPECT_EQ(a.frame, b.frame);
    ASSERT_EQ(a.state.size(), b.state.size());
    for (size_t k = 0; k < a.state.size(); ++k) EXPECT_TRUE(SameBits(a.state[k], b.state[k]));
    ASSERT_EQ(a.part_motions.size(), b.part_motions.size());
    for (size_t p = 0; p < a.part_motions.size(); ++p) {
      for (int k = 0; k < 4; ++k) {
        EXPECT_TRUE(SameBits(a.part_motions[p].rotation.coeffs()[k],
                             b.part_motions[p].rotation.coeffs()[k]));
      }
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(SameBits(a.part_motions[p].translation[k], b.part_motions[p].translation[k]));
      }
    }
    ASSERT_EQ(a.joint_positions.size(), b.joint_positions.size());
    for (size_t k = 0; k < a.joint_positions.size(); ++k) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(SameBits(a.joint_positions[k][c], b.joint_positions[k][c]));
      }
    }
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.collisions, b.collisions);
    EXPECT_TRUE(SameBits(a.initial_cost, b.initial_cost));
    EXPECT_TRUE(SameBits(a.final_cost, b.final_cost));
    EXPECT_EQ(a.lm_iterations, b.lm_iterations);
    EXPECT_EQ(a.outer_iterations, b.outer_iterations);
    EXPECT_EQ(a.num_csps, b.num_csps);
    EXPECT_EQ(a.num_forward_residuals, b.num_forward_residuals);
    EXPECT_EQ(a.num_backward_residuals, b.num_backward_residuals);
    EXPECT_TRUE(SameBits(a.prepare_ms, b.prepare_ms));
    EXPECT_TRUE(SameBits(a.sfs_ms, b.sfs_ms));
    EXPECT_TRUE(SameBits(a.align_ms, b.align_ms));
    EXPECT_TRUE(SameBits(a.total_ms, b.total_ms));
  }
  // The summary is derived from the frames.
  std::ifstream in(dir + "/track.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["frames"], nlohmann::json::array({3, 9}));
  EXPECT_EQ(j["summary"]["num_frames"], 4);
  EXPECT_EQ(j["summary"]["num_reinitialised"], 1);
  EXPECT_EQ(j["summary"]["num_failed"], 1);
  EXPECT_DOUBLE_EQ(j["summary"]["median_frame_ms"].get<double>(), 86.5);
  EXPECT_DOUBLE_EQ(j["summary"]["total_s"].get<double>(), (85 + 86 + 87 + 88) / 1000.0);
  EXPECT_EQ(j["joints"][1]["parent_part"], 2);
}

TEST(TrackResultTest, WriterRejectsInconsistentFrames) {
  const std::string dir = TestDir("writer");
  TrackResult result = MakeResult(2);
  result.frames[1].state.pop_back();
  Status s = WriteTrackResult(dir, result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frames[1] (frame 5): state has 21 values, the DOF layout 22"),
            std::string::npos)
      << s.message();
  result = MakeResult(2);
  result.frames[1].frame = 3;
  s = WriteTrackResult(dir, result);
  EXPECT_NE(s.message().find("frame numbers must increase"), std::string::npos) << s.message();
  result = MakeResult(2);
  result.frames[0].part_motions[2].rotation.coeffs() *= 2.0;
  s = WriteTrackResult(dir, result);
  EXPECT_NE(s.message().find("unit quaternion"), std::string::npos) << s.message();
  result = MakeResult(2);
  result.frames[0].collisions = {"a;b"};
  s = WriteTrackResult(dir, result);
  EXPECT_NE(s.message().find("collision 'a;b'"), std::string::npos) << s.message();
  result = MakeResult(0);
  s = WriteTrackResult(dir, result);
  EXPECT_NE(s.message().find("at least one tracked frame"), std::string::npos) << s.message();
  EXPECT_FALSE(fs::exists(dir + "/track.json"));
}

class TrackResultHostileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TestDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    ASSERT_TRUE(WriteTrackResult(dir_, MakeResult(3)).ok());
  }
  std::vector<std::string> Lines(const std::string& file) {
    std::ifstream in(dir_ + "/" + file);
    std::vector<std::string> lines;
    std::string line;
    while (std::getline(in, line)) lines.push_back(line);
    return lines;
  }
  void WriteLines(const std::string& file, const std::vector<std::string>& lines) {
    std::ofstream out(dir_ + "/" + file);
    for (const auto& l : lines) out << l << "\n";
  }
  nlohmann::json Json() {
    std::ifstream in(dir_ + "/track.json");
    return nlohmann::json::parse(in);
  }
  void WriteJson(const nlohmann::json& j) { std::ofstream(dir_ + "/track.json") << j.dump(2); }
  std::string Error() {
    const StatusOr<TrackResult> result = ReadTrackResult(dir_);
    EXPECT_FALSE(result.ok());
    return result.message();
  }
  // Replaces field `column` (0-based) of line `line` (0-based, 0 = header).
  void ReplaceField(const std::string& file, int line, int column, const std::string& value) {
    std::vector<std::string> lines = Lines(file);
    std::string& row = lines[line];
    size_t start = 0;
    for (int k = 0; k < column; ++k) start = row.find(',', start) + 1;
    size_t end = row.find(',', start);
    if (end == std::string::npos) end = row.size();
    row.replace(start, end - start, value);
    WriteLines(file, lines);
  }
  std::string dir_;
};

TEST_F(TrackResultHostileTest, TrackJsonThatIsNotAFileIsNamed) {
  fs::remove(dir_ + "/track.json");
  fs::create_symlink(dir_ + "/track.json", dir_ + "/track.json");  // a loop of one link
  EXPECT_EQ(Error(), dir_ + "/track.json: cannot access (Too many levels of symbolic links)");
  fs::remove(dir_ + "/track.json");
  fs::create_directory(dir_ + "/track.json");
  EXPECT_EQ(Error(), dir_ + "/track.json: is a directory, expected a file");
}

TEST_F(TrackResultHostileTest, MissingFiles) {
  fs::remove(dir_ + "/frames.csv");
  EXPECT_NE(Error().find(dir_ + "/frames.csv: cannot open (missing or unreadable file)"),
            std::string::npos)
      << Error();
  fs::remove(dir_ + "/config.json");
  EXPECT_NE(Error().find(dir_ + "/config.json: cannot open"), std::string::npos) << Error();
  fs::remove(dir_ + "/track.json");
  EXPECT_NE(Error().find(dir_ + "/track.json: missing (not a track output directory"),
            std::string::npos)
      << Error();
  const StatusOr<TrackResult> none = ReadTrackResult(dir_ + "/no_such_dir");
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.message().find("no_such_dir/track.json: missing"), std::string::npos);
}

TEST_F(TrackResultHostileTest, IncompleteDirectoryIsRefused) {
  nlohmann::json j = Json();
  j["complete"] = false;
  WriteJson(j);
  EXPECT_NE(Error().find(dir_ + "/track.json: field 'complete': expected true (the directory is "
                                "incomplete"),
            std::string::npos)
      << Error();
  j.erase("complete");
  WriteJson(j);
  EXPECT_NE(Error().find("field 'complete': expected true"), std::string::npos) << Error();
  std::ofstream(dir_ + "/track.json") << "{\"format\": \"sfsat-track\", ";
  EXPECT_NE(Error().find(dir_ + "/track.json: malformed JSON"), std::string::npos) << Error();
}

TEST_F(TrackResultHostileTest, BadTrackJsonFields) {
  nlohmann::json j = Json();
  j["format"] = "sfsat-model";
  WriteJson(j);
  EXPECT_NE(Error().find("track.json: field 'format': expected \"sfsat-track\", got "
                         "\"sfsat-model\""),
            std::string::npos)
      << Error();
  j = Json();
  j["format"] = "sfsat-track";
  j["joints"][3]["parent_part"] = 1;
  WriteJson(j);
  EXPECT_NE(Error().find("track.json: field 'joints[3].parent_part': expected 4"),
            std::string::npos)
      << Error();
  j["joints"][3]["parent_part"] = 4;
  j["joints"][1]["hinge_axis"] = {2, 0, 0};
  WriteJson(j);
  EXPECT_NE(Error().find("track.json: field 'joints[1].hinge_axis': expected a unit vector"),
            std::string::npos)
      << Error();
  j["joints"][1]["hinge_axis"] = {1, 0, 0};
  j["dof_layout"][2]["size"] = 3;
  WriteJson(j);
  EXPECT_NE(Error().find("field 'dof_layout[2]': expected {name: \"left_elbow\", offset: 9, size: "
                         "1}"),
            std::string::npos)
      << Error();
  j["dof_layout"][2]["size"] = 1;
  j["summary"]["num_failed"] = 0;
  WriteJson(j);
  EXPECT_NE(Error().find("track.json: field 'summary': expected num_reinitialised 1 and "
                         "num_failed 1"),
            std::string::npos)
      << Error();
  j["summary"]["num_failed"] = 1;
  j.erase("torso_pivot_m");
  WriteJson(j);
  EXPECT_NE(Error().find("field 'torso_pivot_m': expected a value (missing)"), std::string::npos)
      << Error();
}

TEST_F(TrackResultHostileTest, BadHeader) {
  std::vector<std::string> lines = Lines("state.csv");
  lines[0].replace(lines[0].find("left_elbow_angle_rad"), 20, "left_elbow_angle_deg");
  WriteLines("state.csv", lines);
  EXPECT_NE(Error().find(dir_ + "/state.csv:1: unexpected header"), std::string::npos) << Error();
  EXPECT_NE(Error().find("column 11 should be 'left_elbow_angle_rad', got 'left_elbow_angle_deg'"),
            std::string::npos)
      << Error();
}

TEST_F(TrackResultHostileTest, WrongRowOrder) {
  std::vector<std::string> lines = Lines("part_motions.csv");
  std::swap(lines[2], lines[3]);  // torso, left_upper_arm, left_lower_arm -> swapped
  WriteLines("part_motions.csv", lines);
  EXPECT_NE(Error().find(dir_ + "/part_motions.csv:3:2 (part): expected 'left_upper_arm', got "
                                "'left_lower_arm'"),
            std::string::npos)
      << Error();
  lines = Lines("state.csv");
  std::swap(lines[2], lines[3]);  // frames 3, 7, 5
  WriteLines("state.csv", lines);
  EXPECT_NE(Error().find(dir_ + "/state.csv:4:1 (frame): expected a frame after 7 (rows are "
                                "ordered by frame), got 5"),
            std::string::npos)
      << Error();
  lines = Lines("state.csv");
  std::swap(lines[1], lines[2]);  // frames 7, 3, 5
  WriteLines("state.csv", lines);
  EXPECT_NE(Error().find(dir_ + "/state.csv:2:1 (frame): expected the first frame of "
                                "track.json's 'frames' (3), got 7"),
            std::string::npos)
      << Error();
}

TEST_F(TrackResultHostileTest, NonUnitQuaternion) {
  ReplaceField("part_motions.csv", 5, 3, "0.9");
  EXPECT_NE(Error().find(dir_ + "/part_motions.csv:6:3 (qw): quaternion (w, x, y, z) is not unit"),
            std::string::npos)
      << Error();
}

TEST_F(TrackResultHostileTest, WrongColumnCount) {
  std::vector<std::string> lines = Lines("joint_positions.csv");
  lines[4] += ",0.5";
  WriteLines("joint_positions.csv", lines);
  EXPECT_NE(Error().find(dir_ + "/joint_positions.csv:5:1 (frame): expected 5 comma-separated "
                                "fields, got 6"),
            std::string::npos)
      << Error();
  lines = Lines("joint_positions.csv");
  lines.pop_back();
  WriteLines("joint_positions.csv", lines);
  EXPECT_NE(Error().find("joint_positions.csv: expected 30 rows (3 frames x 10 joints and end "
                         "sites), got 29"),
            std::string::npos)
      << Error();
}

TEST_F(TrackResultHostileTest, BadFramesFields) {
  ReplaceField("frames.csv", 2, 1, "lost");
  EXPECT_NE(Error().find(dir_ + "/frames.csv:3:2 (status): expected 'ok', 'reinitialised' or "
                                "'failed', got 'lost'"),
            std::string::npos)
      << Error();
  ReplaceField("frames.csv", 2, 1, "reinitialised");
  ReplaceField("frames.csv", 1, 6, "-4");
  EXPECT_NE(Error().find(dir_ + "/frames.csv:2:7 (num_csps): expected an integer in [0, "),
            std::string::npos)
      << Error();
  ReplaceField("frames.csv", 1, 6, "4");
  ReplaceField("frames.csv", 1, 13, "nan");
  EXPECT_NE(Error().find(dir_ + "/frames.csv:2:14 (total_ms): expected a finite number, got "
                                "'nan'"),
            std::string::npos)
      << Error();
  ReplaceField("frames.csv", 1, 13, "1");
  ReplaceField("frames.csv", 1, 9, "a-b;;c-d");
  EXPECT_NE(Error().find(dir_ + "/frames.csv:2:10 (collisions): expected ';'-separated part "
                                "pairs"),
            std::string::npos)
      << Error();
  ReplaceField("frames.csv", 1, 9, "a-b;c-d");
  const StatusOr<TrackResult> ok = ReadTrackResult(dir_);
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_EQ(ok->frames[0].collisions, (std::vector<std::string>{"a-b", "c-d"}));
}

TEST_F(TrackResultHostileTest, OverwriteRemovesStaleCompleteFlag) {
  // A writer that fails half-way must not leave the old "complete" track.json.
  TrackResult bad = MakeResult(3);
  bad.frames[0].joint_positions.clear();
  ASSERT_FALSE(WriteTrackResult(dir_, bad).ok());
  // Validation fails before anything is touched: the old output is still complete.
  EXPECT_TRUE(ReadTrackResult(dir_).ok());
  // A failure while writing files (state.csv is a directory) leaves no track.json.
  fs::remove(dir_ + "/state.csv");
  fs::create_directories(dir_ + "/state.csv");
  ASSERT_FALSE(WriteTrackResult(dir_, MakeResult(3)).ok());
  EXPECT_FALSE(fs::exists(dir_ + "/track.json"));
  EXPECT_NE(Error().find("track.json: missing"), std::string::npos);
}

}  // namespace
}  // namespace sfsat
