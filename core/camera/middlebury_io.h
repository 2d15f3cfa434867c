// Middlebury multi-view stereo calibration files (*_par.txt) as a CameraRig.
//
// Format (Seitz et al., CVPR 2006 data sets): a first line with the number of
// images N, then N lines
//   imgname.png k11 k12 k13 k21 k22 k23 k31 k32 k33 r11 r12 r13 r21 r22 r23 r31 r32 r33 t1 t2 t3
// with projection P = K [R t]: R, t is cam_from_world (world units of the data
// set; the dino and temple sets are in metres), K upper triangular, image origin
// top-left with pixel centres at integer coordinates (as in sfsat). The files
// carry no image size and no distortion; the caller gives the size (all images
// of a set share it). Camera names are the image names without extension.
#pragma once

#include <string>
#include <vector>

#include "core/camera/rig.h"
#include "core/util/status.h"

namespace sfsat {

struct MiddleburyCalibration {
  CameraRig rig;                         // one camera per line, in file order
  std::vector<std::string> image_names;  // "dinoSR0001.png", ...
};

// Reads par_path. Errors name the file and line, e.g.
//   "dinoSR_par.txt:3: expected 22 fields (name + 21 numbers), got 20".
// K must have zero skew (|k12| <= 1e-6 fx), k21 = k31 = k32 = 0, k33 != 0 (K is
// divided by k33); R must be a rotation (orthonormal within 1e-4, det > 0).
StatusOr<MiddleburyCalibration> ReadMiddleburyCalibration(const std::string& par_path,
                                                          int image_width, int image_height);

}  // namespace sfsat
