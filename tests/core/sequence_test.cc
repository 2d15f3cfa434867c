#include "core/sequence/sequence.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

namespace sfsat {
namespace {

namespace fs = std::filesystem;

std::string TestDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/sequence_test/" + name;
  fs::remove_all(dir);
  return dir;
}

CameraRig SmallRig() {
  RingRigOptions options;
  options.num_cameras = 2;
  options.width = 32;
  options.height = 24;
  return MakeRingRig(options);
}

SequenceInfo SmallInfo(const CameraRig& rig, int frames = 3) {
  SequenceInfo info;
  info.fps = 25.0;
  info.num_frames = frames;
  for (const Camera& c : rig.cameras) info.camera_names.push_back(c.name);
  info.width = 32;
  info.height = 24;
  info.scenario = "unit";
  info.provenance = {{"generator", "sequence_test"}, {"seed", 42}};
  return info;
}

cv::Mat TestImage(int camera, int frame) {
  cv::Mat image(24, 32, CV_8UC3);
  for (int r = 0; r < 24; ++r) {
    for (int c = 0; c < 32; ++c) {
      image.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uint8_t>(r * 10 + camera),
                                            static_cast<uint8_t>(c * 7 + frame), 200);
    }
  }
  return image;
}

cv::Mat TestMask(int camera, int frame) {
  cv::Mat mask = cv::Mat::zeros(24, 32, CV_8UC1);
  cv::circle(mask, cv::Point(10 + frame, 12 + camera), 6, cv::Scalar(255), cv::FILLED);
  return mask;
}

// Writes a complete sequence with several threads writing frames at once.
void WriteSequence(const std::string& dir, const CameraRig& rig, const SequenceInfo& info) {
  auto writer = SequenceWriter::Create(dir, info, rig);
  ASSERT_TRUE(writer.ok()) << writer.message();
  std::vector<std::thread> threads;
  std::vector<Status> results(info.num_frames);
  for (int f = 0; f < info.num_frames; ++f) {
    threads.emplace_back([&, f] {
      for (int c = 0; c < rig.size(); ++c) {
        Status s = writer->WriteImage(c, f, TestImage(c, f));
        if (s.ok()) s = writer->WriteMask(c, f, TestMask(c, f));
        if (!s.ok()) results[f] = s;
      }
    });
  }
  for (auto& t : threads) t.join();
  for (const Status& s : results) ASSERT_TRUE(s.ok()) << s.message();
  const Status finalized = writer->Finalize();
  ASSERT_TRUE(finalized.ok()) << finalized.message();
}

TEST(SequenceTest, FrameFileName) {
  EXPECT_EQ(FrameFileName(0), "000000.png");
  EXPECT_EQ(FrameFileName(42), "000042.png");
}

TEST(SequenceTest, RoundTrip) {
  const std::string dir = TestDir("round_trip");
  const CameraRig rig = SmallRig();
  const SequenceInfo info = SmallInfo(rig);
  WriteSequence(dir, rig, info);
  auto reader = SequenceReader::Open(dir);
  ASSERT_TRUE(reader.ok()) << reader.message();
  EXPECT_EQ(reader->info().num_frames, 3);
  EXPECT_EQ(reader->info().camera_names, info.camera_names);
  EXPECT_DOUBLE_EQ(reader->info().fps, 25.0);
  EXPECT_EQ(reader->info().scenario, "unit");
  EXPECT_EQ(reader->info().provenance["seed"], 42);
  ASSERT_EQ(reader->calibration().size(), 2);
  EXPECT_LT((reader->calibration().cameras[1].cam_from_world.ToMatrix() -
             rig.cameras[1].cam_from_world.ToMatrix())
                .norm(),
            1e-12);
  for (int c = 0; c < 2; ++c) {
    for (int f = 0; f < 3; ++f) {
      auto image = reader->ReadImage(c, f);
      ASSERT_TRUE(image.ok()) << image.message();
      EXPECT_EQ(cv::norm(*image, TestImage(c, f), cv::NORM_INF), 0);
      auto mask = reader->ReadMask(c, f);
      ASSERT_TRUE(mask.ok()) << mask.message();
      EXPECT_EQ(cv::norm(*mask, TestMask(c, f), cv::NORM_INF), 0);
    }
  }
  // PNGs on disk are RGB: the blue-channel constant 200 sits in channel 2 of BGR.
  EXPECT_EQ(reader->ImagePath(1, 2), dir + "/images/cam01/000002.png");
  EXPECT_EQ(reader->MaskPath(0, 0), dir + "/masks/cam00/000000.png");
  EXPECT_FALSE(reader->ReadImage(2, 0).ok());
  EXPECT_FALSE(reader->ReadImage(0, 3).ok());
}

TEST(SequenceTest, WriterValidatesFrames) {
  const std::string dir = TestDir("writer_validates");
  const CameraRig rig = SmallRig();
  auto writer = SequenceWriter::Create(dir, SmallInfo(rig), rig);
  ASSERT_TRUE(writer.ok()) << writer.message();
  EXPECT_NE(writer->WriteImage(0, 0, cv::Mat::zeros(24, 32, CV_8UC1)).message().find("CV_8UC3"),
            std::string::npos);
  EXPECT_NE(writer->WriteImage(0, 0, cv::Mat::zeros(20, 32, CV_8UC3)).message().find("32x20"),
            std::string::npos);
  cv::Mat gray_mask = TestMask(0, 0);
  gray_mask.at<uint8_t>(3, 3) = 128;
  EXPECT_NE(writer->WriteMask(0, 0, gray_mask).message().find("0 or 255"), std::string::npos);
  EXPECT_NE(writer->WriteMask(0, 5, TestMask(0, 0)).message().find("frame 5 out of range"),
            std::string::npos);
  // Finalize refuses while frames are missing, and names the first missing file.
  ASSERT_TRUE(writer->WriteImage(0, 0, TestImage(0, 0)).ok());
  const Status finalize = writer->Finalize();
  EXPECT_NE(finalize.message().find(dir + "/masks/cam00/000000.png: missing"), std::string::npos)
      << finalize.message();
  EXPECT_FALSE(fs::exists(dir + "/sequence.json"));
}

TEST(SequenceTest, IncompleteSequenceIsRefused) {
  const std::string dir = TestDir("incomplete");
  const CameraRig rig = SmallRig();
  auto writer = SequenceWriter::Create(dir, SmallInfo(rig), rig);
  ASSERT_TRUE(writer.ok());
  auto reader = SequenceReader::Open(dir);
  ASSERT_FALSE(reader.ok());
  // The writer has not finished: the folder holds no sequence.json yet.
  EXPECT_EQ(reader.message(), dir +
                                  "/sequence.json: missing: the folder is not a sequence, or an "
                                  "incomplete one (its writer did not finish); re-render it");
  // A sequence.json that says complete: false (e.g. written by another tool).
  WriteSequence(dir, rig, SmallInfo(rig));
  std::ifstream in(dir + "/sequence.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["complete"] = false;
  std::ofstream(dir + "/sequence.json") << j.dump();
  reader = SequenceReader::Open(dir);
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.message().find("field 'complete'"), std::string::npos) << reader.message();
  EXPECT_NE(reader.message().find("incomplete"), std::string::npos) << reader.message();
}

TEST(SequenceTest, OverwriteProtection) {
  const std::string dir = TestDir("overwrite");
  const CameraRig rig = SmallRig();
  WriteSequence(dir, rig, SmallInfo(rig, 3));
  auto refused = SequenceWriter::Create(dir, SmallInfo(rig), rig, /*overwrite=*/false);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("already holds a complete sequence"), std::string::npos);
  EXPECT_TRUE(SequenceReader::Open(dir).ok());  // untouched
  // Overwriting with a shorter sequence leaves no stale frames behind.
  WriteSequence(dir, rig, SmallInfo(rig, 2));
  EXPECT_FALSE(fs::exists(dir + "/images/cam00/000002.png"));
  auto reader = SequenceReader::Open(dir);
  ASSERT_TRUE(reader.ok());
  EXPECT_EQ(reader->info().num_frames, 2);
}

class SequenceHostileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TestDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    rig_ = SmallRig();
    WriteSequence(dir_, rig_, SmallInfo(rig_));
    std::ifstream in(dir_ + "/sequence.json");
    json_ = nlohmann::json::parse(in);
  }
  std::string OpenError(const nlohmann::json& j) {
    std::ofstream(dir_ + "/sequence.json") << j.dump(2);
    auto reader = SequenceReader::Open(dir_);
    EXPECT_FALSE(reader.ok());
    return reader.message();
  }
  std::string dir_;
  CameraRig rig_;
  nlohmann::json json_;
};

TEST_F(SequenceHostileTest, MissingFields) {
  for (const char* field : {"fps", "num_frames", "camera_names", "width", "format", "provenance"}) {
    nlohmann::json j = json_;
    j.erase(field);
    const std::string message = OpenError(j);
    EXPECT_NE(message.find(dir_ + "/sequence.json: field '" + std::string(field) + "': missing"),
              std::string::npos)
        << message;
  }
}

TEST_F(SequenceHostileTest, BadFields) {
  nlohmann::json j = json_;
  j["format"] = "something-else";
  EXPECT_NE(OpenError(j).find("field 'format'"), std::string::npos);
  j = json_;
  j["version"] = 2;
  EXPECT_NE(OpenError(j).find("field 'version': version 2 is not supported"), std::string::npos);
  j = json_;
  j["fps"] = -1;
  EXPECT_NE(OpenError(j).find("field 'fps': expected a positive number"), std::string::npos);
  j = json_;
  j["width"] = "wide";
  EXPECT_NE(OpenError(j).find("field 'width': expected a positive integer"), std::string::npos);
  j = json_;
  j["camera_names"] = {"cam00", "cam07"};
  const std::string message = OpenError(j);
  EXPECT_NE(message.find("camera 'cam07'"), std::string::npos) << message;
  j = json_;
  j["width"] = 64;
  EXPECT_NE(OpenError(j).find("disagrees with the image size 64x24"), std::string::npos);
}

// A key the format does not define, and a key given twice, are errors naming
// the key (nlohmann alone would ignore the one and keep the last of the other).
TEST_F(SequenceHostileTest, UnknownAndRepeatedKeys) {
  nlohmann::json j = json_;
  j["colour"] = true;
  EXPECT_EQ(OpenError(j),
            dir_ +
                "/sequence.json: field 'colour': unknown key (expected one of: format, "
                "version, fps, num_frames, camera_names, width, height, scenario, "
                "provenance, complete)");
  std::string text = json_.dump();
  text.insert(1, "\"fps\": 1000, ");
  std::ofstream(dir_ + "/sequence.json") << text;
  EXPECT_EQ(SequenceReader::Open(dir_).message(),
            dir_ + "/sequence.json: key 'fps' is given twice");
}

// Camera names become folders under images/ and masks/: a name that leaves them
// is refused, naming the field.
TEST_F(SequenceHostileTest, CameraNamesStayInsideTheSequence) {
  for (const std::string name : {"..", "../../etc", "/abs", "."}) {
    nlohmann::json j = json_;
    j["camera_names"] = {name, "cam01"};
    const std::string message = OpenError(j);
    EXPECT_EQ(message.rfind(dir_ + "/sequence.json: field 'camera_names': camera '" + name +
                                "': not a plain file name (",
                            0),
              0u)
        << message;
  }
}

// A render that was interrupted left only its staging folder beside the target:
// the reader says the sequence is incomplete rather than missing.
TEST(SequenceTest, InterruptedRenderIsReportedIncomplete) {
  const std::string dir = TestDir("interrupted");
  fs::create_directories(dir + ".partial-777/images/cam00");
  std::ofstream(dir + ".partial-777/images/cam00/000000.png") << "\x89PNG";
  auto reader = SequenceReader::Open(dir);
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.message().find(dir + ": incomplete sequence (its writer was interrupted"),
            std::string::npos)
      << reader.message();
  fs::remove_all(dir + ".partial-777");
}

TEST_F(SequenceHostileTest, MalformedJson) {
  std::ofstream(dir_ + "/sequence.json") << "{\"format\": \"sfsat-sequence\", ";
  auto reader = SequenceReader::Open(dir_);
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.message().find(dir_ + "/sequence.json: malformed JSON"), std::string::npos)
      << reader.message();
}

TEST_F(SequenceHostileTest, TruncatedPng) {
  auto reader = SequenceReader::Open(dir_);
  ASSERT_TRUE(reader.ok()) << reader.message();
  const std::string path = reader->ImagePath(1, 1);
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 2);
  auto image = reader->ReadImage(1, 1);
  ASSERT_FALSE(image.ok());
  EXPECT_NE(image.message().find(path + ": cannot decode PNG"), std::string::npos)
      << image.message();
  fs::remove(path);
  image = reader->ReadImage(1, 1);
  EXPECT_NE(image.message().find(path + ": missing file"), std::string::npos) << image.message();
}

TEST_F(SequenceHostileTest, WrongImageContents) {
  auto reader = SequenceReader::Open(dir_);
  ASSERT_TRUE(reader.ok());
  // A gray image where color is expected, a color mask, a wrong size, a gray mask value.
  cv::imwrite(reader->ImagePath(0, 0), cv::Mat::zeros(24, 32, CV_8UC1));
  EXPECT_NE(reader->ReadImage(0, 0).message().find("expected an 8-bit RGB image, got 1 channel"),
            std::string::npos)
      << reader->ReadImage(0, 0).message();
  cv::imwrite(reader->MaskPath(0, 0), cv::Mat::zeros(24, 32, CV_8UC3));
  EXPECT_NE(reader->ReadMask(0, 0).message().find("single-channel"), std::string::npos);
  cv::imwrite(reader->MaskPath(0, 1), cv::Mat::zeros(24, 32, CV_16UC1));
  EXPECT_EQ(reader->ReadMask(0, 1).message(),
            reader->MaskPath(0, 1) + ": 16-bit, expected 8-bit (an 8-bit single-channel mask)");
  cv::imwrite(reader->ImagePath(0, 1), cv::Mat::zeros(12, 32, CV_8UC3));
  EXPECT_NE(reader->ReadImage(0, 1).message().find("image is 32x12, expected 32x24"),
            std::string::npos);
  // A small file whose header claims a 50000x50000 image: refused before decoding.
  {
    std::vector<uint8_t> png;
    ASSERT_TRUE(cv::imencode(".png", cv::Mat::zeros(24, 32, CV_8UC1), png));
    const uint8_t huge[8] = {0, 0, 0xc3, 0x50, 0, 0, 0xc3, 0x50};  // 50000, 50000
    std::copy(huge, huge + 8, png.begin() + 16);
    std::ofstream(reader->MaskPath(1, 1), std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    EXPECT_EQ(reader->ReadMask(1, 1).message(),
              reader->MaskPath(1, 1) +
                  ": image is 50000x50000, expected 32x24 (the size in its PNG header; not "
                  "decoded)");
  }
  cv::Mat mask = TestMask(0, 1);
  mask.at<uint8_t>(0, 0) = 7;
  cv::imwrite(reader->MaskPath(0, 1), mask);
  EXPECT_NE(reader->ReadMask(0, 1).message().find(reader->MaskPath(0, 1) +
                                                  ": mask values must be 0 or 255"),
            std::string::npos);
  cv::Mat image16(24, 32, CV_16UC3, cv::Scalar(1000, 2000, 3000));
  cv::imwrite(reader->ImagePath(1, 0), image16);
  EXPECT_EQ(reader->ReadImage(1, 0).message(),
            reader->ImagePath(1, 0) + ": 16-bit, expected 8-bit (an 8-bit RGB image)");
}

TEST_F(SequenceHostileTest, MissingCalibration) {
  fs::remove(dir_ + "/extri.yml");
  auto reader = SequenceReader::Open(dir_);
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.message().find(dir_ + "/extri.yml: cannot open"), std::string::npos)
      << reader.message();
}

}  // namespace
}  // namespace sfsat
