// The sequence on disk, format v1 (docs/sequence_format.md).
//
//   <sequence>/
//     sequence.json            format "sfsat-sequence", version 1, fps, num_frames,
//                              camera names, image size, scenario, provenance, complete
//     intri.yml, extri.yml     OpenCV FileStorage calibration, EasyMocap layout
//     images/<cam>/000000.png  8-bit RGB color
//     masks/<cam>/000000.png   8-bit silhouette, 0 / 255
//     gt/                      ground truth (see ground_truth.h); never read by the tracker
//
// In memory, color images are cv::Mat CV_8UC3 in OpenCV's BGR order (so
// cv::imwrite writes an RGB PNG); masks are CV_8UC1 with values 0 or 255.
//
// A writer creates the directory, writes frames, and only Finalize() writes
// sequence.json with "complete": true; a reader refuses a sequence whose
// sequence.json is missing or not complete, so partial output is never taken
// for a finished sequence.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/camera/rig.h"
#include "core/util/status.h"

namespace sfsat {

inline constexpr const char* kSequenceFormatName = "sfsat-sequence";
inline constexpr int kSequenceFormatVersion = 1;
// Largest image side a sequence may declare (as the rig's, core/camera/rig.h); each
// image and mask file's header must then give exactly the declared size, checked
// before it is decoded.
inline constexpr int kMaxSequenceImageSide = 16384;

struct SequenceInfo {
  double fps = 30.0;
  int num_frames = 0;
  std::vector<std::string> camera_names;
  int width = 0;              // pixels, same for every camera
  int height = 0;             // pixels
  std::string scenario;       // scenario name, e.g. "kick"
  nlohmann::json provenance;  // generator, commit, seed, options, noise profile
};

// Frame file name: 6-digit zero-padded index + ".png" ("000042.png").
std::string FrameFileName(int frame);

class SequenceWriter {
 public:
  // Creates dir (and parents). Fails if dir holds a complete sequence unless
  // overwrite is true. Writes intri.yml / extri.yml right away. When dir already
  // holds a sequence (it has sequence.json), that file and the images/ and masks/
  // folders are removed first so no stale frame survives; gt/ is left alone.
  // Creates every images/<cam> and masks/<cam> folder, so WriteImage and WriteMask
  // may be called concurrently from several threads (each writes its own file).
  // Camera names must match the calibration's, in order, and every camera's
  // intrinsics must have the sequence's width x height.
  static StatusOr<SequenceWriter> Create(const std::string& dir, const SequenceInfo& info,
                                         const CameraRig& calibration, bool overwrite = true);
  // Both validate the indices, the type (CV_8UC3; CV_8UC1 with values 0 / 255 only)
  // and the size; errors name the file.
  Status WriteImage(int camera, int frame, const cv::Mat& bgr) const;
  Status WriteMask(int camera, int frame, const cv::Mat& mask) const;
  // Checks every image and mask file exists, then writes sequence.json (atomically,
  // through a temporary file and a rename).
  Status Finalize() const;
  const std::string& dir() const { return dir_; }
  const SequenceInfo& info() const { return info_; }

 private:
  std::string dir_;
  SequenceInfo info_;
};

class SequenceReader {
 public:
  // Reads and validates sequence.json, intri.yml and extri.yml. Errors name the
  // file and the field.
  static StatusOr<SequenceReader> Open(const std::string& dir);
  const SequenceInfo& info() const { return info_; }
  const CameraRig& calibration() const { return calibration_; }
  const std::string& dir() const { return dir_; }
  // Reads and validates one image (size, type); errors name the file.
  StatusOr<cv::Mat> ReadImage(int camera, int frame) const;  // CV_8UC3 BGR
  StatusOr<cv::Mat> ReadMask(int camera, int frame) const;   // CV_8UC1 0/255
  std::string ImagePath(int camera, int frame) const;
  std::string MaskPath(int camera, int frame) const;

 private:
  std::string dir_;
  SequenceInfo info_;
  CameraRig calibration_;
};

}  // namespace sfsat
