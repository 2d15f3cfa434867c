#include "core/image/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace sfsat {
namespace {

namespace fs = std::filesystem;

std::string TestDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/image_io_test/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ImageIoTest, DepthConversion) {
  cv::Mat metres(1, 6, CV_32FC1);
  metres.at<float>(0) = 1.2344f;
  metres.at<float>(1) = 0.0f;
  metres.at<float>(2) = -1.0f;
  metres.at<float>(3) = std::numeric_limits<float>::quiet_NaN();
  metres.at<float>(4) = 100.0f;   // beyond 65.535 m: saturates
  metres.at<float>(5) = 0.0004f;  // rounds to 0 mm but is a surface: 1 mm
  const cv::Mat mm = DepthMetresToMillimetres(metres);
  ASSERT_EQ(mm.type(), CV_16UC1);
  EXPECT_EQ(mm.at<uint16_t>(0), 1234);
  EXPECT_EQ(mm.at<uint16_t>(1), 0);
  EXPECT_EQ(mm.at<uint16_t>(2), 0);
  EXPECT_EQ(mm.at<uint16_t>(3), 0);
  EXPECT_EQ(mm.at<uint16_t>(4), 65535);
  EXPECT_EQ(mm.at<uint16_t>(5), 1);
  const cv::Mat back = DepthMillimetresToMetres(mm);
  EXPECT_NEAR(back.at<float>(0), 1.234f, 1e-6);
  EXPECT_EQ(back.at<float>(1), 0.0f);
}

TEST(ImageIoTest, DepthAndLabelRoundTrip) {
  const std::string dir = TestDir("round_trip");
  cv::Mat depth(12, 16, CV_16UC1);
  cv::Mat labels(12, 16, CV_8UC1);
  for (int r = 0; r < 12; ++r) {
    for (int c = 0; c < 16; ++c) {
      depth.at<uint16_t>(r, c) = static_cast<uint16_t>(r * 5000 + c);
      labels.at<uint8_t>(r, c) = static_cast<uint8_t>((r + c) % 10);
    }
  }
  ASSERT_TRUE(WriteDepthPng(dir + "/d.png", depth).ok());
  ASSERT_TRUE(WriteLabelPng(dir + "/l.png", labels).ok());
  auto d = ReadDepthPng(dir + "/d.png", cv::Size(16, 12));
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(cv::norm(*d, depth, cv::NORM_INF), 0);
  auto l = ReadLabelPng(dir + "/l.png", 9, cv::Size(16, 12));
  ASSERT_TRUE(l.ok()) << l.message();
  EXPECT_EQ(cv::norm(*l, labels, cv::NORM_INF), 0);
}

TEST(ImageIoTest, HostileInputs) {
  const std::string dir = TestDir("hostile");
  const cv::Mat labels(8, 8, CV_8UC1, cv::Scalar(12));
  ASSERT_TRUE(WriteLabelPng(dir + "/l.png", labels).ok());
  EXPECT_NE(ReadLabelPng(dir + "/l.png", 9)
                .message()
                .find(dir + "/l.png: label 12 exceeds the largest valid label 9"),
            std::string::npos);
  // An 8-bit file where 16-bit depth is expected.
  EXPECT_NE(ReadDepthPng(dir + "/l.png")
                .message()
                .find("l.png: 8-bit, expected 16-bit (a 16-bit single-channel depth PNG"),
            std::string::npos);
  EXPECT_NE(ReadLabelPng(dir + "/l.png", 255, cv::Size(9, 8))
                .message()
                .find("image is 8x8, expected 9x8"),
            std::string::npos);
  // Truncated PNG.
  cv::Mat big(64, 64, CV_16UC1);
  cv::randu(big, 0, 65535);
  ASSERT_TRUE(WriteDepthPng(dir + "/d.png", big).ok());
  fs::resize_file(dir + "/d.png", fs::file_size(dir + "/d.png") / 3);
  EXPECT_NE(ReadDepthPng(dir + "/d.png").message().find(dir + "/d.png: cannot decode PNG"),
            std::string::npos)
      << ReadDepthPng(dir + "/d.png").message();
  EXPECT_NE(ReadDepthPng(dir + "/none.png").message().find("none.png: missing file"),
            std::string::npos);
  EXPECT_NE(WriteDepthPng(dir + "/x.png", labels).message().find("CV_16UC1"), std::string::npos);
  EXPECT_NE(WriteLabelPng(dir + "/x.png", big).message().find("CV_8UC1"), std::string::npos);
}

TEST(ImageIoTest, BinaryMaskCheck) {
  cv::Mat mask(7, 33, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(3, 2, 20, 4)).setTo(255);
  EXPECT_TRUE(IsBinaryMask(mask));
  for (const cv::Point p : {cv::Point(0, 0), cv::Point(32, 6), cv::Point(17, 3)}) {
    for (int value : {1, 128, 254}) {
      cv::Mat bad = mask.clone();
      bad.at<uint8_t>(p) = static_cast<uint8_t>(value);
      EXPECT_FALSE(IsBinaryMask(bad)) << p << " " << value;
    }
  }
}

TEST(ImageIoTest, ContactSheetLayout) {
  std::vector<cv::Mat> tiles = {
      cv::Mat(20, 30, CV_8UC3, cv::Scalar(0, 0, 255)), cv::Mat(10, 30, CV_8UC1, cv::Scalar(128)),
      cv::Mat(20, 20, CV_16UC1, cv::Scalar(1000)), cv::Mat(20, 30, CV_32FC1, cv::Scalar(2.5))};
  const cv::Mat sheet = MakeContactSheet(tiles, 3, {"color", "gray", "depth"});
  ASSERT_EQ(sheet.type(), CV_8UC3);
  // 3 columns of 30 px, 2 rows of 20 px plus a caption band, 4 px gaps.
  EXPECT_EQ(sheet.cols, 3 * 30 + 4 * 4);
  EXPECT_GT(sheet.rows, 2 * 20 + 3 * 4);
  const int band = (sheet.rows - 2 * 20 - 3 * 4) / 2;
  // Tile 0 is red, centred in cell 0; tile 2 (16-bit) is stretched to white.
  EXPECT_EQ(sheet.at<cv::Vec3b>(4 + band + 10, 4 + 15), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(sheet.at<cv::Vec3b>(4 + band + 10, 4 + 2 * 34 + 15), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(sheet.at<cv::Vec3b>(4 + band + 10, 4 + 34 + 15), cv::Vec3b(128, 128, 128));
  // The caption band of tile 0 has white text pixels; tile 3's (no caption) has none.
  const cv::Mat caption0 = sheet(cv::Rect(4, 4, 30, band));
  cv::Mat gray;
  cv::extractChannel(caption0, gray, 0);
  EXPECT_GT(cv::countNonZero(gray > 200), 0);
  const cv::Mat caption3 = sheet(cv::Rect(4, 4 + 20 + band + 4, 30, band));
  cv::extractChannel(caption3, gray, 0);
  EXPECT_EQ(cv::countNonZero(gray > 200), 0);
  EXPECT_TRUE(MakeContactSheet({}, 3).empty());
}

TEST(ImageIoTest, ColorizeLabels) {
  cv::Mat labels(1, 3, CV_8UC1);
  labels.at<uint8_t>(0) = 0;
  labels.at<uint8_t>(1) = 2;
  labels.at<uint8_t>(2) = 3;
  const cv::Mat colors = ColorizeLabels(labels);
  EXPECT_EQ(colors.at<cv::Vec3b>(0), cv::Vec3b(0, 0, 0));
  EXPECT_NE(colors.at<cv::Vec3b>(1), colors.at<cv::Vec3b>(2));
}

}  // namespace
}  // namespace sfsat
