#include "core/camera/middlebury_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace sfsat {
namespace {

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/middlebury_io";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

const char* kGoodLine =
    "img0001.png 3310.4 0 316.73 0 3325.5 200.55 0 0 1 "
    "-0.14396457836077139 0.96965263281337499 0.19760617153779569 "
    "-0.90366580603479685 -0.047433352550261522 -0.42560419233334673 "
    "-0.40331536459778505 -0.23984130575212276 0.88306936201487163 "
    "-0.010415508744 -0.0294278883669 0.673097816109\n";

TEST(MiddleburyIoTest, ReadsCamerasAndProjectsLikeKRt) {
  const std::string path = WriteFile("good_par.txt", std::string("1\n") + kGoodLine);
  auto calib = ReadMiddleburyCalibration(path, 640, 480);
  ASSERT_TRUE(calib.ok()) << calib.message();
  ASSERT_EQ(calib->rig.size(), 1);
  EXPECT_EQ(calib->image_names[0], "img0001.png");
  const Camera& cam = calib->rig.cameras[0];
  EXPECT_EQ(cam.name, "img0001");
  EXPECT_EQ(cam.intrinsics.width, 640);
  EXPECT_DOUBLE_EQ(cam.intrinsics.fx, 3310.4);
  EXPECT_DOUBLE_EQ(cam.intrinsics.cy, 200.55);
  // P = K [R t] applied to a world point equals Camera::Project.
  Eigen::Matrix3d k, r;
  k << 3310.4, 0, 316.73, 0, 3325.5, 200.55, 0, 0, 1;
  r << -0.14396457836077139, 0.96965263281337499, 0.19760617153779569, -0.90366580603479685,
      -0.047433352550261522, -0.42560419233334673, -0.40331536459778505, -0.23984130575212276,
      0.88306936201487163;
  const Eigen::Vector3d t(-0.010415508744, -0.0294278883669, 0.673097816109);
  const Eigen::Vector3d x(-0.02, 0.03, -0.02);
  const Eigen::Vector3d h = k * (r * x + t);
  auto uv = cam.Project(x);
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), h.x() / h.z(), 1e-3);  // R is re-orthonormalised (~1e-8)
  EXPECT_NEAR(uv->y(), h.y() / h.z(), 1e-3);
}

TEST(MiddleburyIoTest, HostileFilesNameFileAndLine) {
  auto expect = [](const std::string& name, const std::string& text, const std::string& msg) {
    const std::string path = WriteFile(name, text);
    auto calib = ReadMiddleburyCalibration(path, 640, 480);
    ASSERT_FALSE(calib.ok()) << name;
    EXPECT_NE(calib.message().find(msg), std::string::npos) << calib.message();
    EXPECT_NE(calib.message().find(name), std::string::npos) << calib.message();
  };
  expect("empty_par.txt", "", "file is empty");
  expect("count_par.txt", "two\n", ":1: expected the number of images");
  expect("short_par.txt", std::string("1\n") + "img.png 1 2 3\n", ":2: expected 22 fields");
  std::string bad_number = std::string("1\n") + kGoodLine;
  bad_number.replace(bad_number.find("3310.4"), 6, "33x0.4");
  expect("number_par.txt", bad_number, ":2: field 2: expected a number, got '33x0.4'");
  expect("mismatch_par.txt", std::string("2\n") + kGoodLine,
         "announces 2 images but the file has 1");
  std::string skew = std::string("1\n") + kGoodLine;
  skew.replace(skew.find(" 0 316.73"), 9, " 5 316.73");
  expect("skew_par.txt", skew, ":2: K: skew");
  std::string not_rotation = std::string("1\n") + kGoodLine;
  not_rotation.replace(not_rotation.find("-0.14396457836077139"), 20, "-0.54396457836077139");
  expect("rot_par.txt", not_rotation, ":2: R: expected a rotation matrix");
  auto missing = ReadMiddleburyCalibration("/nonexistent/x_par.txt", 640, 480);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("/nonexistent/x_par.txt: cannot open file"), std::string::npos);
  auto bad_size = ReadMiddleburyCalibration(WriteFile("size_par.txt", "0\n"), 0, 480);
  ASSERT_FALSE(bad_size.ok());
  EXPECT_NE(bad_size.message().find("image size must be positive"), std::string::npos);
}

TEST(MiddleburyIoTest, ReadsTheDinoCalibration) {
  const std::string path =
      std::string(SFSAT_SHARED_DATA_DIR) + "/multiview/dinoSparseRing/dinoSR_par.txt";
  ASSERT_TRUE(std::filesystem::exists(path)) << "third-party test data missing: " << path;
  auto calib = ReadMiddleburyCalibration(path, 640, 480);
  ASSERT_TRUE(calib.ok()) << calib.message();
  ASSERT_EQ(calib->rig.size(), 16);
  // The dino's bounding box centre is in front of and inside every view.
  const Eigen::Vector3d centre(-0.0255, 0.0247, -0.0212);
  for (const Camera& cam : calib->rig.cameras) {
    auto uv = cam.Project(centre);
    ASSERT_TRUE(uv.has_value()) << cam.name;
    EXPECT_TRUE(cam.InImage(*uv)) << cam.name << " " << uv->transpose();
  }
}

}  // namespace
}  // namespace sfsat
