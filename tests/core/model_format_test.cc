// Articulated model format v1 (core/model/): round trips, validation and
// hostile inputs whose error messages must name the file and the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "core/camera/rig.h"
#include "core/io/output_folder.h"
#include "core/model/articulated_model.h"
#include "core/model/articulated_model_io.h"
#include "core/model/model_points_ply.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A fresh folder already marked a complete model, so that hostile tests which
// write model files by hand reach the check of those files.
std::string TestDir(const std::string& name) {
  const fs::path dir = fs::path(SFSAT_TEST_TMP_DIR) / "model_format" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_TRUE(WriteOutputMarker(dir.string(), "model").ok());
  return dir.string();
}

ArticulatedModel MakeModel() {
  ArticulatedModel model = DefaultBodyModelStructure();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (ModelJoint& joint : model.joints) {
    joint.position_in_reference_m = Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng));
    if (joint.type == JointType::kHinge) {
      joint.hinge_axis_in_reference = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    }
  }
  model.torso_pivot_in_reference_m = Eigen::Vector3d(0.0, 0.01, 0.95);
  for (int i = 0; i < 50; ++i) {
    ModelPoint p;
    p.position_in_reference_m = Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng));
    // Colors on the 8-bit grid so the round trip is exact.
    for (int c = 0; c < 3; ++c) p.color_rgb[c] = std::floor((u(rng) + 0.5) * 255.0) / 255.0;
    p.part_id = 1 + i % 9;
    model.points.push_back(p);
  }
  RingRigOptions rig;
  rig.num_cameras = 2;
  rig.width = 32;
  rig.height = 24;
  model.reference_cameras = MakeRingRig(rig);
  for (int k = 0; k < 2; ++k) {
    cv::Mat image(24, 32, CV_8UC3);
    cv::randu(image, 0, 255);
    cv::Mat mask = cv::Mat::zeros(24, 32, CV_8UC1);
    mask(cv::Rect(8 + k, 4, 10, 12)).setTo(255);
    model.reference_images.push_back(image);
    model.reference_masks.push_back(mask);
  }
  model.provenance = {{"builder", "model_format_test"}, {"frame", 0}};
  return model;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}
void WriteJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2);
}

// Writes a valid model, lets `edit` damage model.json, and returns the read error.
std::string ErrorAfterJsonEdit(const std::string& name,
                               const std::function<void(nlohmann::json*)>& edit) {
  const std::string dir = TestDir(name);
  EXPECT_TRUE(WriteArticulatedModel(dir, MakeModel()).ok());
  nlohmann::json j = ReadJson(dir + "/model.json");
  edit(&j);
  WriteJson(dir + "/model.json", j);
  const StatusOr<ArticulatedModel> read = ReadArticulatedModel(dir);
  EXPECT_FALSE(read.ok());
  return read.message();
}

TEST(ModelFormatTest, DefaultStructureHas22Dof) {
  const ArticulatedModel model = DefaultBodyModelStructure();
  ASSERT_EQ(model.parts.size(), 9u);
  ASSERT_EQ(model.joints.size(), 8u);
  EXPECT_TRUE(model.Validate().ok()) << model.Validate().message();
  EXPECT_EQ(model.NumDof(), 22);
  const std::vector<DofBlock> layout = model.DofLayout();
  ASSERT_EQ(layout.size(), 9u);
  EXPECT_EQ(layout[0].name, "torso");
  EXPECT_EQ(layout[0].size, 6);
  int offset = 6;
  for (size_t j = 0; j < model.joints.size(); ++j) {
    EXPECT_EQ(layout[j + 1].offset, offset);
    EXPECT_EQ(layout[j + 1].size, model.joints[j].dof());
    const bool hinge = model.joints[j].role.find("elbow") != std::string::npos ||
                       model.joints[j].role.find("knee") != std::string::npos;
    EXPECT_EQ(model.joints[j].type == JointType::kHinge, hinge) << model.joints[j].role;
    offset += layout[j + 1].size;
  }
  EXPECT_EQ(model.FindJoint("left_knee") >= 0, true);
  EXPECT_EQ(model.FindPart(9), 8);
}

TEST(ModelFormatTest, RoundTrip) {
  const std::string dir = TestDir("round_trip");
  const ArticulatedModel model = MakeModel();
  ASSERT_TRUE(WriteArticulatedModel(dir, model).ok());
  for (const char* file : {"model.json", "points.ply", "intri.yml", "extri.yml", "images/cam00.png",
                           "masks/cam01.png"}) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / file)) << file;
  }
  const StatusOr<ArticulatedModel> read = ReadArticulatedModel(dir);
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_EQ(read->parts.size(), model.parts.size());
  for (size_t i = 0; i < model.parts.size(); ++i) {
    EXPECT_EQ(read->parts[i].id, model.parts[i].id);
    EXPECT_EQ(read->parts[i].name, model.parts[i].name);
    EXPECT_EQ(read->parts[i].parent_id, model.parts[i].parent_id);
  }
  ASSERT_EQ(read->joints.size(), model.joints.size());
  for (size_t i = 0; i < model.joints.size(); ++i) {
    EXPECT_EQ(read->joints[i].role, model.joints[i].role);
    EXPECT_EQ(read->joints[i].child_part_id, model.joints[i].child_part_id);
    EXPECT_EQ(read->joints[i].type, model.joints[i].type);
    EXPECT_NEAR(
        (read->joints[i].position_in_reference_m - model.joints[i].position_in_reference_m).norm(),
        0.0, 1e-12);
    if (model.joints[i].type == JointType::kHinge) {
      EXPECT_NEAR(
          (read->joints[i].hinge_axis_in_reference - model.joints[i].hinge_axis_in_reference)
              .norm(),
          0.0, 1e-12);
    }
  }
  EXPECT_NEAR((read->torso_pivot_in_reference_m - model.torso_pivot_in_reference_m).norm(), 0,
              1e-12);
  ASSERT_EQ(read->points.size(), model.points.size());
  for (size_t i = 0; i < model.points.size(); ++i) {
    // Positions are stored as float.
    EXPECT_NEAR(
        (read->points[i].position_in_reference_m - model.points[i].position_in_reference_m).norm(),
        0.0, 1e-6);
    EXPECT_NEAR((read->points[i].color_rgb - model.points[i].color_rgb).norm(), 0.0, 1e-9);
    EXPECT_EQ(read->points[i].part_id, model.points[i].part_id);
  }
  ASSERT_EQ(read->reference_cameras.size(), 2);
  EXPECT_EQ(read->reference_cameras.cameras[1].name, "cam01");
  EXPECT_NEAR(read->reference_cameras.cameras[1].intrinsics.fx,
              model.reference_cameras.cameras[1].intrinsics.fx, 1e-9);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(cv::norm(read->reference_images[k], model.reference_images[k], cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(read->reference_masks[k], model.reference_masks[k], cv::NORM_INF), 0.0);
  }
  EXPECT_EQ(read->provenance.at("builder"), "model_format_test");
  // The stored DOF layout is there for people and other tools.
  const nlohmann::json j = ReadJson(dir + "/model.json");
  EXPECT_EQ(j.at("num_dof"), 22);
  EXPECT_EQ(j.at("dof_layout").at(1).at("name"), "left_shoulder");
}

TEST(ModelFormatTest, ModelWithoutReferenceViewsRoundTrips) {
  const std::string dir = TestDir("no_views");
  ArticulatedModel model = MakeModel();
  model.reference_cameras.cameras.clear();
  model.reference_images.clear();
  model.reference_masks.clear();
  ASSERT_TRUE(WriteArticulatedModel(dir, model).ok());
  const StatusOr<ArticulatedModel> read = ReadArticulatedModel(dir);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(read->points.size(), 50u);
  EXPECT_EQ(read->reference_cameras.size(), 0);
}

TEST(ModelFormatTest, ValidateNamesTheField) {
  {
    ArticulatedModel m = MakeModel();
    m.joints[5].hinge_axis_in_reference = Eigen::Vector3d(1, 1, 0);
    EXPECT_THAT(m.Validate().message(), HasSubstr("joints[5].hinge_axis: expected a unit vector"));
  }
  {
    ArticulatedModel m = MakeModel();
    m.parts[3].id = 2;
    EXPECT_THAT(m.Validate().message(), HasSubstr("parts[3].id: duplicate part id 2"));
  }
  {
    ArticulatedModel m = MakeModel();
    std::swap(m.parts[1], m.parts[2]);  // left_lower_arm before its parent
    EXPECT_THAT(m.Validate().message(), HasSubstr("parts[1].parent"));
    EXPECT_THAT(m.Validate().message(), HasSubstr("parents-first"));
  }
  {
    ArticulatedModel m = MakeModel();
    m.points[7].part_id = 12;
    EXPECT_THAT(m.Validate().message(), HasSubstr("points[7].part: 12 is not a part id"));
  }
  {
    ArticulatedModel m = MakeModel();
    m.points[3].color_rgb.x() = 1.5;
    EXPECT_THAT(m.Validate().message(), HasSubstr("points[3].color"));
  }
  {
    ArticulatedModel m = MakeModel();
    m.joints.pop_back();
    EXPECT_THAT(m.Validate().message(), HasSubstr("joints: expected one joint per non-root part"));
  }
  {
    ArticulatedModel m = MakeModel();
    m.joints[2].child_part_id = m.joints[1].child_part_id;
    EXPECT_THAT(m.Validate().message(), HasSubstr("joints[2].child_part"));
  }
  {
    ArticulatedModel m = MakeModel();
    m.reference_masks[1] = cv::Mat::zeros(10, 10, CV_8UC1);
    EXPECT_THAT(m.Validate().message(), HasSubstr("reference mask of camera 'cam01'"));
  }
  {
    ArticulatedModel m = MakeModel();
    m.reference_images.pop_back();
    EXPECT_THAT(m.Validate().message(), HasSubstr("one image and one mask per reference camera"));
  }
  {
    ArticulatedModel m = MakeModel();
    m.joints[2].hinge_axis_in_reference = Eigen::Vector3d(1, 1, 0);  // a ball: axis unused
    EXPECT_TRUE(m.Validate().ok());
  }
}

TEST(ModelFormatTest, WriterRefusesInvalidModel) {
  ArticulatedModel m = MakeModel();
  m.parts[0].parent_id = 3;
  const Status status = WriteArticulatedModel(TestDir("invalid_write"), m);
  EXPECT_THAT(status.message(), HasSubstr("parts[0].parent"));
}

// A folder without the completion marker (a writer that did not finish, or files
// copied by hand) is refused before any of its files is read, even when
// model.json and the images are all present.
TEST(ModelFormatTest, UnmarkedFolderIsRefusedAsIncomplete) {
  const std::string dir = TestDir("unmarked");
  ASSERT_TRUE(WriteArticulatedModel(dir, MakeModel()).ok());
  ASSERT_TRUE(ReadArticulatedModel(dir).ok());
  fs::remove(fs::path(dir) / kOutputMarkerFile);
  EXPECT_EQ(ReadArticulatedModel(dir).status().message(),
            dir +
                ": incomplete model folder (no valid sfsat_output.json: its writer did not "
                "finish); write it again");
  EXPECT_THAT(ReadArticulatedModel(dir + "/none").status().message(),
              HasSubstr("not found (expected a model folder)"));
  // A marker of another kind of output is refused as well.
  ASSERT_TRUE(WriteOutputMarker(dir, "sequence").ok());
  EXPECT_EQ(ReadArticulatedModel(dir).status().message(),
            dir + ": holds an sfsat sequence output, expected a model");
}

// A rewrite that fails part-way leaves a folder that reads as incomplete, never
// the old reference images under a new model.json.
TEST(ModelFormatTest, FailedRewriteIsRefusedAsIncomplete) {
  const std::string dir = TestDir("failed_rewrite");
  const ArticulatedModel model = MakeModel();
  ASSERT_TRUE(WriteArticulatedModel(dir, model).ok());
  fs::remove_all(fs::path(dir) / "masks");
  std::ofstream(fs::path(dir) / "masks") << "a file where the masks folder goes";
  ASSERT_FALSE(WriteArticulatedModel(dir, model).ok());
  EXPECT_THAT(ReadArticulatedModel(dir).message(), HasSubstr(": incomplete model folder"));
}

TEST(ModelFormatTest, HostileModelJson) {
  using nlohmann::json;
  EXPECT_THAT(ReadArticulatedModel(TestDir("empty_dir")).message(),
              HasSubstr("model.json: cannot open"));
  {
    const std::string dir = TestDir("bad_json");
    std::ofstream(dir + "/model.json") << "{ \"format\": ";
    EXPECT_THAT(ReadArticulatedModel(dir).message(), HasSubstr("model.json: malformed JSON"));
  }
  EXPECT_THAT(ErrorAfterJsonEdit("format", [](json* j) { (*j)["format"] = "other"; }),
              HasSubstr("model.json: field 'format': expected \"sfsat-articulated-model\""));
  EXPECT_THAT(ErrorAfterJsonEdit("version", [](json* j) { (*j)["version"] = 2; }),
              HasSubstr("field 'version': expected 1, got 2"));
  EXPECT_THAT(ErrorAfterJsonEdit("no_parts", [](json* j) { j->erase("parts"); }),
              HasSubstr("field 'parts': expected a value (missing)"));
  EXPECT_THAT(ErrorAfterJsonEdit("unknown_top", [](json* j) { (*j)["scale"] = 2; }),
              HasSubstr("model.json: field 'scale': unknown key (expected one of: format, "
                        "version, parts, joints, torso_pivot_m,"));
  EXPECT_THAT(ErrorAfterJsonEdit("unknown_part", [](json* j) { (*j)["parts"][0]["colour"] = 1; }),
              HasSubstr("model.json: field 'parts[0].colour': unknown key (expected one of: id, "
                        "name, parent)"));
  EXPECT_THAT(ErrorAfterJsonEdit("unknown_points", [](json* j) { (*j)["points"]["n"] = 1; }),
              HasSubstr("model.json: field 'points.n': unknown key (expected one of: file, "
                        "count)"));
  EXPECT_THAT(ErrorAfterJsonEdit("part_id", [](json* j) { (*j)["parts"][2]["id"] = "two"; }),
              HasSubstr("field 'parts[2].id': expected an integer"));
  EXPECT_THAT(
      ErrorAfterJsonEdit("joint_type", [](json* j) { (*j)["joints"][1]["type"] = "slider"; }),
      HasSubstr("field 'joints[1].type': expected \"ball\" or \"hinge\", got \"slider\""));
  EXPECT_THAT(ErrorAfterJsonEdit("position",
                                 [](json* j) {
                                   (*j)["joints"][0]["position_m"] = {1, 2};
                                 }),
              HasSubstr("field 'joints[0].position_m': expected an array of 3 numbers"));
  EXPECT_THAT(
      ErrorAfterJsonEdit("axis_missing", [](json* j) { (*j)["joints"][5].erase("hinge_axis"); }),
      HasSubstr("field 'joints[5].hinge_axis': expected a value (missing)"));
  EXPECT_THAT(ErrorAfterJsonEdit("axis_norm",
                                 [](json* j) {
                                   (*j)["joints"][5]["hinge_axis"] = {0, 2, 0};
                                 }),
              HasSubstr("field 'joints[5].hinge_axis': expected a unit vector"));
  EXPECT_THAT(ErrorAfterJsonEdit("cycle", [](json* j) { (*j)["parts"][1]["parent"] = 3; }),
              HasSubstr("model.json: parts[1].parent"));
  EXPECT_THAT(ErrorAfterJsonEdit("layout", [](json* j) { (*j)["dof_layout"][3]["size"] = 1; }),
              HasSubstr("field 'dof_layout[3]': expected {name: \"right_shoulder\""));
  EXPECT_THAT(ErrorAfterJsonEdit("num_dof", [](json* j) { (*j)["num_dof"] = 24; }),
              HasSubstr("field 'num_dof': expected 22 (derived from the joints), got 24"));
  EXPECT_THAT(ErrorAfterJsonEdit("count", [](json* j) { (*j)["points"]["count"] = 51; }),
              HasSubstr("field 'points.count': expected the number of points"));
  EXPECT_THAT(
      ErrorAfterJsonEdit("camera_path", [](json* j) { (*j)["reference_cameras"][0] = "../cam00"; }),
      HasSubstr("field 'reference_cameras[0]': expected a camera name without '/'"));
  EXPECT_THAT(
      ErrorAfterJsonEdit("camera_unknown", [](json* j) { (*j)["reference_cameras"][1] = "cam07"; }),
      HasSubstr("camera 'cam07' is not in"));
  EXPECT_THAT(ErrorAfterJsonEdit("pivot", [](json* j) { (*j)["torso_pivot_m"] = "x"; }),
              HasSubstr("field 'torso_pivot_m': expected an array of 3 numbers"));
}

// Every part the child of the one before, each joint a ball: the chain to the last
// part has 6 + 3 * (parts - 1) DOFs.
void MakeBallChain(int num_parts, nlohmann::json* j) {
  nlohmann::json parts = nlohmann::json::array(), joints = nlohmann::json::array();
  const nlohmann::json joint_template = (*j)["joints"][0];
  for (int i = 0; i < num_parts; ++i) {
    parts.push_back({{"id", i + 1}, {"name", "link" + std::to_string(i)}, {"parent", i}});
    if (i == 0) continue;
    nlohmann::json joint = joint_template;
    joint["role"] = "joint" + std::to_string(i);
    joint["child_part"] = i + 1;
    joint["type"] = "ball";
    joint.erase("hinge_axis");
    joints.push_back(joint);
  }
  (*j)["parts"] = parts;
  (*j)["joints"] = joints;
}

TEST(ModelFormatTest, KinematicChainsAreBoundedByTheTrackersLimit) {
  ArticulatedModel model;
  for (int i = 0; i < 10; ++i) {
    model.parts.push_back({i + 1, "link" + std::to_string(i), i});
    if (i > 0) {
      ModelJoint joint;
      joint.role = "joint" + std::to_string(i);
      joint.child_part_id = i + 1;
      model.joints.push_back(joint);
    }
  }
  // 10 parts: 6 + 9 * 3 = 33 DOFs to the last, one more than kMaxModelPathDof.
  EXPECT_EQ(model.Validate().message(),
            "parts[9].parent: the kinematic chain from the root to part 'link9' has 33 DOFs (6 "
            "for the torso and those of the joints on the way), more than the tracker's limit "
            "of 32");
  model.joints.back().type = JointType::kHinge;  // 6 + 8 * 3 + 1 = 31
  EXPECT_TRUE(model.Validate().ok()) << model.Validate().message();

  // Through the reader, naming model.json.
  EXPECT_THAT(ErrorAfterJsonEdit("ball_chain", [](nlohmann::json* j) { MakeBallChain(10, j); }),
              HasSubstr("model.json: parts[9].parent: the kinematic chain from the root to part "
                        "'link9' has 33 DOFs"));
}

TEST(ModelFormatTest, HostileImages) {
  {
    const std::string dir = TestDir("mask_values");
    ASSERT_TRUE(WriteArticulatedModel(dir, MakeModel()).ok());
    cv::Mat mask = cv::Mat::zeros(24, 32, CV_8UC1);
    mask.at<uint8_t>(3, 5) = 128;
    cv::imwrite(dir + "/masks/cam01.png", mask);
    EXPECT_THAT(ReadArticulatedModel(dir).message(),
                HasSubstr("masks/cam01.png: expected values 0 or 255, got 128 at pixel (5, 3)"));
  }
  {
    const std::string dir = TestDir("image_size");
    ASSERT_TRUE(WriteArticulatedModel(dir, MakeModel()).ok());
    cv::imwrite(dir + "/images/cam00.png", cv::Mat::zeros(10, 12, CV_8UC3));
    EXPECT_THAT(ReadArticulatedModel(dir).message(),
                HasSubstr("images/cam00.png: expected 32x24 pixels"));
  }
  {
    const std::string dir = TestDir("image_missing");
    ASSERT_TRUE(WriteArticulatedModel(dir, MakeModel()).ok());
    fs::remove(dir + "/images/cam01.png");
    EXPECT_THAT(ReadArticulatedModel(dir).message(), HasSubstr("images/cam01.png: cannot read"));
  }
}

TEST(ModelFormatTest, HostilePointsPly) {
  const auto write_file = [](const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  };
  const std::string dir = TestDir("ply");
  const std::string path = dir + "/p.ply";
  write_file(path, "plx\n");
  EXPECT_THAT(ReadModelPointsPly(path).message(), HasSubstr("p.ply: not a PLY file"));
  write_file(path,
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
             "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
             "end_header\n0 0 0 1 2 3\n");
  EXPECT_THAT(ReadModelPointsPly(path).message(),
              HasSubstr("p.ply: element vertex: expected property 'part'"));
  write_file(path,
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
             "property float z\nproperty int part\nend_header\n0 0 0 1\n");
  EXPECT_THAT(ReadModelPointsPly(path).message(),
              HasSubstr("p.ply: element vertex: expected properties red, green, blue"));
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property int part\nend_header\n";
  write_file(path, header + "0 0 0 1 2 3 1\n0.5 0 1 255 0 3 4\n");
  const auto ascii = ReadModelPointsPly(path);
  ASSERT_TRUE(ascii.ok()) << ascii.message();
  EXPECT_EQ((*ascii)[1].part_id, 4);
  EXPECT_DOUBLE_EQ((*ascii)[1].color_rgb.x(), 1.0);
  EXPECT_DOUBLE_EQ((*ascii)[1].position_in_reference_m.x(), 0.5);
  write_file(path, header + "0 0 0 1 2 3 1\n0.5 0 1 255 0 3 -4\n");
  EXPECT_THAT(ReadModelPointsPly(path).message(),
              HasSubstr("p.ply: vertex 1: property 'part': expected a non-negative part id"));
  write_file(path, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  EXPECT_THAT(ReadModelPointsPly(path).message(), HasSubstr("p.ply: truncated header"));

  // A binary file cut short.
  std::vector<ModelPoint> points(3);
  points[2].part_id = 5;
  ASSERT_TRUE(WriteModelPointsPly(path, points).ok());
  const auto size = fs::file_size(path);
  fs::resize_file(path, size - 4);
  EXPECT_THAT(ReadModelPointsPly(path).message(), HasSubstr("p.ply: truncated file"));

  // Unknown part ids in points.ply of a model directory.
  const std::string model_dir = TestDir("ply_part");
  ArticulatedModel model = MakeModel();
  ASSERT_TRUE(WriteArticulatedModel(model_dir, model).ok());
  model.points[4].part_id = 42;
  ASSERT_TRUE(WriteModelPointsPly(model_dir + "/points.ply", model.points).ok());
  EXPECT_THAT(ReadArticulatedModel(model_dir).message(),
              HasSubstr("points.ply: vertex 4: property 'part': 42 is not a part id"));
}

}  // namespace
}  // namespace sfsat
