// Calibration files in OpenCV FileStorage YAML, EasyMocap layout.
//
// intri.yml:  names: [cam00, ...]; K_<name>: 3x3; dist_<name>: 1x5 (k1 k2 p1 p2 k3);
//             plus sfsat's W_<name>, H_<name> (image size, pixels).
// extri.yml:  names; R_<name>: 3x1 Rodrigues of cam_from_world; Rot_<name>: 3x3;
//             T_<name>: 3x1 translation of cam_from_world (metres).
#pragma once

#include <string>

#include "core/camera/rig.h"
#include "core/util/status.h"

namespace sfsat {

Status WriteEasyMocapCalibration(const std::string& intri_path, const std::string& extri_path,
                                 const CameraRig& rig);
StatusOr<CameraRig> ReadEasyMocapCalibration(const std::string& intri_path,
                                             const std::string& extri_path);

}  // namespace sfsat
