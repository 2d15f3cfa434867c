// The input of the body-shape stage: the images and silhouettes of a turntable
// sequence (the subject still, the turntable turning), held in memory, and the
// checks that make bad input fail with a message naming the frame, the camera
// or the file.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/camera/rig.h"
#include "core/sequence/sequence.h"
#include "core/util/status.h"

namespace sfsat {

struct TurntableFrameImages {
  int frame = 0;                    // index in the sequence
  CameraRig rig;                    // the calibration of this frame
  std::vector<cv::Mat> images_bgr;  // CV_8UC3, one per camera
  std::vector<cv::Mat> masks;       // CV_8UC1 0 / 255, one per camera
  // Files the images and masks came from (for messages; may be empty).
  std::vector<std::string> mask_paths;
};

struct TurntableInput {
  std::vector<TurntableFrameImages> frames;  // frames[0] is the reference
  const CameraRig& rig() const { return frames.front().rig; }
};

// At least two frames; every frame has one image and mask per camera of the
// same size as its calibration; the cameras are the same in every frame (the
// turntable turns, the rig does not); no silhouette is empty. Messages name the
// frame and camera, and the mask's file when known.
Status ValidateTurntableInput(const TurntableInput& input);

// Reads the given frames (empty: all) of an opened sequence, on num_threads
// threads, and validates them. Errors name the file.
StatusOr<TurntableInput> ReadTurntableInput(const SequenceReader& sequence,
                                            const std::vector<int>& frames, int num_threads);

}  // namespace sfsat
