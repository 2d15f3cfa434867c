#include "core/camera/calibration_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/geometry/rotation.h"

namespace sfsat {
namespace {

std::string TestDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/calibration_io_test/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void Replace(std::string* text, const std::string& from, const std::string& to) {
  const size_t at = text->find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text->replace(at, from.size(), to);
}

CameraRig TestRig() {
  RingRigOptions options;
  options.num_cameras = 3;
  options.width = 160;
  options.height = 120;
  CameraRig rig = MakeRingRig(options);
  rig.cameras[1].intrinsics.k1 = -0.12;
  rig.cameras[1].intrinsics.k2 = 0.03;
  rig.cameras[1].intrinsics.p1 = 1e-3;
  rig.cameras[1].intrinsics.p2 = -2e-3;
  rig.cameras[1].intrinsics.k3 = 0.004;
  rig.cameras[2].intrinsics.fy = 201.25;
  rig.cameras[2].intrinsics.cx = 80.125;
  return rig;
}

TEST(CalibrationIoTest, RoundTrip) {
  const std::string dir = TestDir("round_trip");
  const CameraRig rig = TestRig();
  ASSERT_TRUE(WriteEasyMocapCalibration(dir + "/intri.yml", dir + "/extri.yml", rig).ok());
  auto read = ReadEasyMocapCalibration(dir + "/intri.yml", dir + "/extri.yml");
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_EQ(read->size(), rig.size());
  for (int i = 0; i < rig.size(); ++i) {
    const Camera& a = rig.cameras[i];
    const Camera& b = read->cameras[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.intrinsics.width, b.intrinsics.width);
    EXPECT_EQ(a.intrinsics.height, b.intrinsics.height);
    EXPECT_LT((a.intrinsics.K() - b.intrinsics.K()).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(a.intrinsics.k1, b.intrinsics.k1);
    EXPECT_DOUBLE_EQ(a.intrinsics.k2, b.intrinsics.k2);
    EXPECT_DOUBLE_EQ(a.intrinsics.p1, b.intrinsics.p1);
    EXPECT_DOUBLE_EQ(a.intrinsics.p2, b.intrinsics.p2);
    EXPECT_DOUBLE_EQ(a.intrinsics.k3, b.intrinsics.k3);
    EXPECT_LT((a.cam_from_world.ToMatrix() - b.cam_from_world.ToMatrix()).norm(), 1e-12);
  }
  // The layout other tools read: names sequence, Rodrigues R_, Rot_, T_.
  const std::string extri = ReadText(dir + "/extri.yml");
  for (const char* key : {"names:", "R_cam00: !!opencv-matrix", "Rot_cam02: !!opencv-matrix",
                          "T_cam01: !!opencv-matrix"}) {
    EXPECT_NE(extri.find(key), std::string::npos) << key;
  }
  const std::string intri = ReadText(dir + "/intri.yml");
  EXPECT_NE(intri.find("dist_cam01: !!opencv-matrix"), std::string::npos);
}

// A file as EasyMocap's Python writes it (no W_/H_, quoted names, R_ only).
TEST(CalibrationIoTest, ReadsEasyMocapFilesWithoutImageSize) {
  const std::string dir = TestDir("easymocap");
  WriteText(dir + "/intri.yml", R"(%YAML:1.0
---
names:
   - "01"
K_01: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1000., 0., 512., 0., 1001., 384., 0., 0., 1. ]
dist_01: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0. ]
)");
  WriteText(dir + "/extri.yml", R"(%YAML:1.0
---
names:
   - "01"
R_01: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0., 0., 1.5707963267948966 ]
T_01: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0.5, -0.25, 3. ]
)");
  auto rig = ReadEasyMocapCalibration(dir + "/intri.yml", dir + "/extri.yml");
  ASSERT_TRUE(rig.ok()) << rig.message();
  const Camera& c = rig->cameras[0];
  EXPECT_EQ(c.name, "01");
  EXPECT_EQ(c.intrinsics.width, 0);  // unknown; the sequence fills it in
  EXPECT_DOUBLE_EQ(c.intrinsics.fy, 1001.0);
  EXPECT_DOUBLE_EQ(c.intrinsics.k1, -0.1);
  EXPECT_LT((c.cam_from_world * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(0.5, 0.75, 3)).norm(),
            1e-12);
}

class CalibrationHostileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TestDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    intri_ = dir_ + "/intri.yml";
    extri_ = dir_ + "/extri.yml";
    ASSERT_TRUE(WriteEasyMocapCalibration(intri_, extri_, TestRig()).ok());
  }
  std::string Error() {
    auto rig = ReadEasyMocapCalibration(intri_, extri_);
    EXPECT_FALSE(rig.ok());
    return rig.message();
  }
  std::string dir_, intri_, extri_;
};

TEST_F(CalibrationHostileTest, MissingCameraInExtri) {
  std::string text = ReadText(extri_);
  Replace(&text, "   - cam02\n", "");
  WriteText(extri_, text);
  const std::string message = Error();
  EXPECT_NE(message.find(extri_), std::string::npos) << message;
  EXPECT_NE(message.find("camera 'cam02'"), std::string::npos) << message;
  EXPECT_NE(message.find("missing"), std::string::npos) << message;
}

TEST_F(CalibrationHostileTest, MissingRotationOfAListedCamera) {
  std::string text = ReadText(extri_);
  Replace(&text, "R_cam01:", "X_cam01:");
  Replace(&text, "Rot_cam01:", "Y_cam01:");
  WriteText(extri_, text);
  const std::string message = Error();
  EXPECT_NE(message.find(extri_ + ": field 'Rot_cam01'"), std::string::npos) << message;
}

TEST_F(CalibrationHostileTest, MalformedYaml) {
  WriteText(intri_, "%YAML:1.0\n---\nnames: [cam00\nK_cam00: {{{ : ]\n");
  const std::string message = Error();
  EXPECT_NE(message.find(intri_), std::string::npos) << message;
  EXPECT_NE(message.find("malformed"), std::string::npos) << message;
}

// OpenCV keeps one of two values given for a key: the reader refuses the file.
TEST_F(CalibrationHostileTest, KeyGivenTwice) {
  std::string text = ReadText(extri_);
  const size_t first = text.find("T_cam01:");
  const size_t next = text.find("\n", text.find("data:", first));
  text += text.substr(first, next + 1 - first);
  WriteText(extri_, text);
  const std::string message = Error();
  EXPECT_THAT(message, ::testing::MatchesRegex(
                           ".*extri.yml: line [0-9]+: key 'T_cam01' is given twice \\(first at "
                           "line [0-9]+\\)"))
      << message;
}

TEST_F(CalibrationHostileTest, WrongMatrixShape) {
  std::string text = ReadText(intri_);
  // K_cam00 as 1x9 instead of 3x3.
  const size_t at = text.find("K_cam00: !!opencv-matrix");
  ASSERT_NE(at, std::string::npos);
  const size_t rows = text.find("rows: 3", at), cols = text.find("cols: 3", at);
  text.replace(cols, 7, "cols: 9");
  text.replace(rows, 7, "rows: 1");
  WriteText(intri_, text);
  const std::string message = Error();
  EXPECT_NE(message.find(intri_ + ": field 'K_cam00': expected a 3x3 matrix, got 1x9"),
            std::string::npos)
      << message;
}

TEST_F(CalibrationHostileTest, NonRotationRot) {
  CameraRig rig = TestRig();
  ASSERT_TRUE(WriteEasyMocapCalibration(intri_, extri_, rig).ok());
  std::string text = ReadText(extri_);
  const size_t at = text.find("Rot_cam00: !!opencv-matrix");
  const size_t data = text.find("data: [", at);
  const size_t end = text.find("]", data);
  text.replace(data, end - data + 1, "data: [ 2., 0., 0., 0., 1., 0., 0., 0., 1. ]");
  Replace(&text, "R_cam00:", "Unused_cam00:");
  WriteText(extri_, text);
  const std::string message = Error();
  EXPECT_NE(message.find(extri_ + ": field 'Rot_cam00': not a rotation matrix"), std::string::npos)
      << message;
}

TEST_F(CalibrationHostileTest, NamesNotAListAndMissingFile) {
  std::string text = ReadText(intri_);
  const size_t at = text.find("names:");
  const size_t end = text.find("K_cam00");
  text.replace(at, end - at, "names: cam00\n");
  WriteText(intri_, text);
  std::string message = Error();
  EXPECT_NE(message.find(intri_ + ": field 'names': expected a list of strings"), std::string::npos)
      << message;
  std::filesystem::remove(intri_);
  message = Error();
  EXPECT_NE(message.find(intri_ + ": cannot open"), std::string::npos) << message;
}

TEST_F(CalibrationHostileTest, MissingDistortion) {
  std::string text = ReadText(intri_);
  Replace(&text, "dist_cam01:", "other_cam01:");
  WriteText(intri_, text);
  const std::string message = Error();
  EXPECT_NE(message.find(intri_ + ": field 'dist_cam01': missing"), std::string::npos) << message;
}

TEST(CalibrationIoTest, RefusesNamesThatCannotBeKeys) {
  CameraRig rig = TestRig();
  rig.cameras[0].name = "cam 0";
  const std::string dir = TestDir("bad_names");
  const Status status = WriteEasyMocapCalibration(dir + "/i.yml", dir + "/e.yml", rig);
  EXPECT_NE(status.message().find("'cam 0'"), std::string::npos) << status.message();
  rig.cameras[0].name = "cam01";
  EXPECT_NE(
      WriteEasyMocapCalibration(dir + "/i.yml", dir + "/e.yml", rig).message().find("duplicate"),
      std::string::npos);
}

}  // namespace
}  // namespace sfsat
