// Calibration files in OpenCV FileStorage YAML, EasyMocap layout.
//
// intri.yml:  names: [cam00, ...]; K_<name>: 3x3; dist_<name>: 1x5 (k1 k2 p1 p2 k3);
//             plus sfsat's W_<name>, H_<name> (image size, pixels).
// extri.yml:  names; R_<name>: 3x1 Rodrigues of cam_from_world; Rot_<name>: 3x3;
//             T_<name>: 3x1 translation of cam_from_world (metres).
//
// Reading (compatible with files EasyMocap writes):
//  - W_/H_ are optional; when absent the image size is 0 x 0 and the caller (the
//    sequence reader) fills it in from sequence.json.
//  - dist_ may be 1x5 or 5x1; R_ and T_ may be 3x1 or 1x3.
//  - Rot_ is used when present (it must be a rotation to 1e-6 and agree with R_,
//    when both are given, to 1e-5 rad); otherwise R_ (Rodrigues).
//  - K must be [fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0.
//  - Cameras come in intri.yml's `names` order; each must be listed in extri.yml.
// Errors name the file and the field ("intri.yml: field 'K_cam00': expected a 3x3
// matrix, got 1x9"); malformed YAML is reported with the file name.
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
