#include "core/sequence/sequence.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/camera/calibration_io.h"
#include "core/image/image_io.h"
#include "core/io/contained_path.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"

namespace sfsat {
namespace fs = std::filesystem;

std::string FrameFileName(int frame) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%06d.png", frame);
  return buffer;
}

namespace {

constexpr const char* kInfoFile = "sequence.json";

std::string Join(const std::string& dir, const std::string& a) {
  return (fs::path(dir) / a).string();
}

Status CheckInfo(const SequenceInfo& info, const CameraRig& rig) {
  if (!(info.fps > 0.0) || !std::isfinite(info.fps))
    return Status::Error("sequence: fps must be > 0");
  if (info.num_frames < 1) return Status::Error("sequence: num_frames must be >= 1");
  if (info.width < 1 || info.height < 1) {
    return Status::Error("sequence: width and height must be positive pixels");
  }
  if (info.camera_names.empty()) return Status::Error("sequence: no cameras");
  if (static_cast<int>(info.camera_names.size()) != rig.size()) {
    return Status::Error("sequence: " + std::to_string(info.camera_names.size()) +
                         " camera names but the calibration has " + std::to_string(rig.size()) +
                         " cameras");
  }
  std::set<std::string> seen;
  for (int i = 0; i < rig.size(); ++i) {
    const std::string& name = info.camera_names[i];
    SFSAT_RETURN_IF_ERROR(CheckPathComponent(name, "sequence: camera name"));
    if (!seen.insert(name).second)
      return Status::Error("sequence: duplicate camera '" + name + "'");
    if (rig.cameras[i].name != name) {
      return Status::Error("sequence: camera " + std::to_string(i) + " is '" + name +
                           "' but the calibration's camera " + std::to_string(i) + " is '" +
                           rig.cameras[i].name + "'");
    }
    const CameraIntrinsics& c = rig.cameras[i].intrinsics;
    if (c.width != info.width || c.height != info.height) {
      return Status::Error("sequence: camera '" + name + "' is " + std::to_string(c.width) + "x" +
                           std::to_string(c.height) + " but the sequence is " +
                           std::to_string(info.width) + "x" + std::to_string(info.height));
    }
  }
  return Status::Ok();
}

nlohmann::json InfoToJson(const SequenceInfo& info, bool complete) {
  nlohmann::json j;
  j["format"] = kSequenceFormatName;
  j["version"] = kSequenceFormatVersion;
  j["fps"] = info.fps;
  j["num_frames"] = info.num_frames;
  j["camera_names"] = info.camera_names;
  j["width"] = info.width;
  j["height"] = info.height;
  j["scenario"] = info.scenario;
  j["provenance"] = info.provenance.is_null() ? nlohmann::json::object() : info.provenance;
  j["complete"] = complete;
  return j;
}

bool IsCompleteSequence(const std::string& dir) {
  auto json = ReadJsonFile(Join(dir, kInfoFile));
  if (!json.ok() || !json->is_object()) return false;
  return json->value("complete", false) == true;
}

StatusOr<SequenceInfo> InfoFromJson(const std::string& path, const nlohmann::json& j) {
  auto field = [&](const char* name) { return path + ": field '" + std::string(name) + "'"; };
  if (!j.is_object()) return Status::Error(path + ": expected a JSON object");
  for (const char* name : {"format", "version", "fps", "num_frames", "camera_names", "width",
                           "height", "scenario", "provenance", "complete"}) {
    if (!j.contains(name)) return Status::Error(field(name) + ": missing");
  }
  SFSAT_RETURN_IF_ERROR(
      JsonFieldReader(path).KnownKeys(j, "",
                                      {"format", "version", "fps", "num_frames", "camera_names",
                                       "width", "height", "scenario", "provenance", "complete"}));
  if (!j["format"].is_string() || j["format"].get<std::string>() != kSequenceFormatName) {
    return Status::Error(field("format") + ": expected \"" + std::string(kSequenceFormatName) +
                         "\"");
  }
  if (!j["version"].is_number_integer())
    return Status::Error(field("version") + ": expected an integer");
  if (j["version"].get<int>() != kSequenceFormatVersion) {
    return Status::Error(field("version") + ": version " + std::to_string(j["version"].get<int>()) +
                         " is not supported (expected " + std::to_string(kSequenceFormatVersion) +
                         ")");
  }
  if (!j["complete"].is_boolean())
    return Status::Error(field("complete") + ": expected true or false");
  if (!j["complete"].get<bool>()) {
    return Status::Error(field("complete") +
                         ": the sequence is incomplete (its writer did not finish); re-render it");
  }
  SequenceInfo info;
  if (!j["fps"].is_number() || !(j["fps"].get<double>() > 0.0)) {
    return Status::Error(field("fps") + ": expected a positive number");
  }
  info.fps = j["fps"].get<double>();
  auto positive_int = [&](const char* name, int* out) -> Status {
    const nlohmann::json& v = j[name];
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 100000000) {
      return Status::Error(field(name) + ": expected a positive integer");
    }
    *out = v.get<int>();
    return Status::Ok();
  };
  SFSAT_RETURN_IF_ERROR(positive_int("num_frames", &info.num_frames));
  SFSAT_RETURN_IF_ERROR(positive_int("width", &info.width));
  SFSAT_RETURN_IF_ERROR(positive_int("height", &info.height));
  for (const auto& [name, side] : {std::pair{"width", info.width}, {"height", info.height}}) {
    if (side > kMaxSequenceImageSide) {
      return Status::Error(field(name) + ": expected at most " +
                           std::to_string(kMaxSequenceImageSide) + " pixels, got " +
                           std::to_string(side));
    }
  }
  const nlohmann::json& names = j["camera_names"];
  if (!names.is_array() || names.empty()) {
    return Status::Error(field("camera_names") + ": expected a non-empty list of strings");
  }
  for (const nlohmann::json& name : names) {
    if (!name.is_string() || name.get<std::string>().empty()) {
      return Status::Error(field("camera_names") + ": expected a non-empty list of strings");
    }
    // Each name is a folder under images/ and masks/.
    SFSAT_RETURN_IF_ERROR(
        CheckPathComponent(name.get<std::string>(), field("camera_names") + ": camera"));
    info.camera_names.push_back(name.get<std::string>());
  }
  if (!j["scenario"].is_string()) return Status::Error(field("scenario") + ": expected a string");
  info.scenario = j["scenario"].get<std::string>();
  if (!j["provenance"].is_object())
    return Status::Error(field("provenance") + ": expected an object");
  info.provenance = j["provenance"];
  return info;
}

}  // namespace

StatusOr<SequenceWriter> SequenceWriter::Create(const std::string& dir, const SequenceInfo& info,
                                                const CameraRig& calibration, bool overwrite) {
  if (dir.empty()) return Status::Error("sequence: empty output directory");
  SFSAT_RETURN_IF_ERROR(CheckInfo(info, calibration).WithContext(dir));
  std::error_code ec;
  const std::string info_path = Join(dir, kInfoFile);
  if (fs::exists(info_path, ec)) {
    if (IsCompleteSequence(dir) && !overwrite) {
      return Status::Error(dir +
                           ": already holds a complete sequence (pass overwrite to replace it)");
    }
    // Invalidate the old sequence first, then drop its frames so stale images of a
    // longer earlier run cannot mix with the new ones. Only done when the folder is
    // recognisably a sequence (it has sequence.json).
    fs::remove(info_path, ec);
    if (ec) return Status::Error(info_path + ": cannot remove: " + ec.message());
    for (const char* sub : {"images", "masks"}) {
      fs::remove_all(Join(dir, sub), ec);
      if (ec) return Status::Error(Join(dir, sub) + ": cannot remove: " + ec.message());
    }
  }
  // Every folder is created here, once, so WriteImage / WriteMask touch no shared
  // state and can run on several threads at once (each writes its own file).
  for (const std::string& name : info.camera_names) {
    for (const char* sub : {"images", "masks"}) {
      const fs::path folder = fs::path(dir) / sub / name;
      fs::create_directories(folder, ec);
      if (ec) return Status::Error(folder.string() + ": cannot create directory: " + ec.message());
    }
  }
  SFSAT_RETURN_IF_ERROR(
      WriteEasyMocapCalibration(Join(dir, "intri.yml"), Join(dir, "extri.yml"), calibration));
  SequenceWriter writer;
  writer.dir_ = dir;
  writer.info_ = info;
  return writer;
}

namespace {

Status CheckFrameIndex(const SequenceInfo& info, int camera, int frame) {
  if (camera < 0 || camera >= static_cast<int>(info.camera_names.size())) {
    return Status::Error("sequence: camera index " + std::to_string(camera) + " out of range [0, " +
                         std::to_string(info.camera_names.size()) + ")");
  }
  if (frame < 0 || frame >= info.num_frames) {
    return Status::Error("sequence: frame " + std::to_string(frame) + " out of range [0, " +
                         std::to_string(info.num_frames) + ")");
  }
  return Status::Ok();
}

std::string FramePath(const std::string& dir, const char* sub, const std::string& camera,
                      int frame) {
  return (fs::path(dir) / sub / camera / FrameFileName(frame)).string();
}

std::string SizeString(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

}  // namespace

Status SequenceWriter::WriteImage(int camera, int frame, const cv::Mat& bgr) const {
  SFSAT_RETURN_IF_ERROR(CheckFrameIndex(info_, camera, frame));
  const std::string path = FramePath(dir_, "images", info_.camera_names[camera], frame);
  if (bgr.type() != CV_8UC3) return Status::Error(path + ": expected a CV_8UC3 BGR image");
  if (bgr.cols != info_.width || bgr.rows != info_.height) {
    return Status::Error(path + ": image is " + SizeString(bgr) + ", expected " +
                         std::to_string(info_.width) + "x" + std::to_string(info_.height));
  }
  return WritePng(path, bgr);
}

Status SequenceWriter::WriteMask(int camera, int frame, const cv::Mat& mask) const {
  SFSAT_RETURN_IF_ERROR(CheckFrameIndex(info_, camera, frame));
  const std::string path = FramePath(dir_, "masks", info_.camera_names[camera], frame);
  if (mask.type() != CV_8UC1) return Status::Error(path + ": expected a CV_8UC1 mask");
  if (mask.cols != info_.width || mask.rows != info_.height) {
    return Status::Error(path + ": mask is " + SizeString(mask) + ", expected " +
                         std::to_string(info_.width) + "x" + std::to_string(info_.height));
  }
  if (!IsBinaryMask(mask)) return Status::Error(path + ": mask values must be 0 or 255");
  return WritePng(path, mask);
}

Status SequenceWriter::Finalize() const {
  for (int c = 0; c < static_cast<int>(info_.camera_names.size()); ++c) {
    for (int f = 0; f < info_.num_frames; ++f) {
      for (const char* sub : {"images", "masks"}) {
        const std::string path = FramePath(dir_, sub, info_.camera_names[c], f);
        std::error_code ec;
        if (!fs::is_regular_file(path, ec)) {
          return Status::Error(path + ": missing; the sequence is not finished");
        }
      }
    }
  }
  return WriteTextFileAtomically(Join(dir_, kInfoFile), JsonText(InfoToJson(info_, true)) + "\n");
}

StatusOr<SequenceReader> SequenceReader::Open(const std::string& dir) {
  const std::string info_path = Join(dir, kInfoFile);
  SFSAT_RETURN_IF_ERROR(CheckNotInterrupted(dir, "sequence"));
  SFSAT_RETURN_IF_ERROR(CheckFolder(dir, "sequence"));
  if (!IsRegularFile(info_path)) {
    return Status::Error(info_path +
                         ": missing: the folder is not a sequence, or an incomplete one (its "
                         "writer did not finish); re-render it");
  }
  SFSAT_ASSIGN_OR_RETURN(const nlohmann::json j, ReadJsonFile(info_path));
  SFSAT_ASSIGN_OR_RETURN(SequenceInfo info, InfoFromJson(info_path, j));
  const std::string intri = Join(dir, "intri.yml");
  const std::string extri = Join(dir, "extri.yml");
  SFSAT_ASSIGN_OR_RETURN(CameraRig rig, ReadEasyMocapCalibration(intri, extri));
  // Order the calibration like sequence.json's camera list.
  CameraRig ordered;
  for (const std::string& name : info.camera_names) {
    const int index = rig.FindCamera(name);
    if (index < 0) {
      return Status::Error(intri + ": field 'names': camera '" + name + "' of " + info_path +
                           " is missing");
    }
    Camera camera = rig.cameras[index];
    CameraIntrinsics& c = camera.intrinsics;
    if (c.width == 0 && c.height == 0) {
      c.width = info.width;
      c.height = info.height;
    } else if (c.width != info.width || c.height != info.height) {
      return Status::Error(intri + ": fields 'W_" + name + "', 'H_" + name +
                           "': " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                           " disagrees with the image size " + std::to_string(info.width) + "x" +
                           std::to_string(info.height) + " in " + info_path);
    }
    ordered.cameras.push_back(camera);
  }
  std::set<std::string> seen;
  for (const std::string& name : info.camera_names) {
    if (!seen.insert(name).second) {
      return Status::Error(info_path + ": field 'camera_names': duplicate camera '" + name + "'");
    }
  }
  SequenceReader reader;
  reader.dir_ = dir;
  reader.info_ = std::move(info);
  reader.calibration_ = std::move(ordered);
  return reader;
}

std::string SequenceReader::ImagePath(int camera, int frame) const {
  return FramePath(dir_, "images", info_.camera_names.at(camera), frame);
}
std::string SequenceReader::MaskPath(int camera, int frame) const {
  return FramePath(dir_, "masks", info_.camera_names.at(camera), frame);
}

StatusOr<cv::Mat> SequenceReader::ReadImage(int camera, int frame) const {
  SFSAT_RETURN_IF_ERROR(CheckFrameIndex(info_, camera, frame));
  const std::string path = ImagePath(camera, frame);
  SFSAT_ASSIGN_OR_RETURN(cv::Mat image,
                         ReadPngUnchanged(path, cv::Size(info_.width, info_.height)));
  SFSAT_RETURN_IF_ERROR(CheckPixelFormat(path, image, CV_8U, 3, "an 8-bit RGB image"));
  if (image.cols != info_.width || image.rows != info_.height) {
    return Status::Error(path + ": image is " + SizeString(image) + ", expected " +
                         std::to_string(info_.width) + "x" + std::to_string(info_.height));
  }
  return image;
}

StatusOr<cv::Mat> SequenceReader::ReadMask(int camera, int frame) const {
  SFSAT_RETURN_IF_ERROR(CheckFrameIndex(info_, camera, frame));
  const std::string path = MaskPath(camera, frame);
  SFSAT_ASSIGN_OR_RETURN(cv::Mat mask, ReadPngUnchanged(path, cv::Size(info_.width, info_.height)));
  SFSAT_RETURN_IF_ERROR(CheckPixelFormat(path, mask, CV_8U, 1, "an 8-bit single-channel mask"));
  if (mask.cols != info_.width || mask.rows != info_.height) {
    return Status::Error(path + ": mask is " + SizeString(mask) + ", expected " +
                         std::to_string(info_.width) + "x" + std::to_string(info_.height));
  }
  if (!IsBinaryMask(mask)) return Status::Error(path + ": mask values must be 0 or 255");
  return mask;
}

}  // namespace sfsat
