// The picture of one joint (joint.png, docs/joint_format.md), as the paper's
// Fig. 1: the reference frame's CSPs by part (grey base, red moving part), the
// moving part's points of every frame carried back into the reference frame by
// the base motion (the limb's swing, colored from red to magenta by frame), and
// the joint (a green disc; hinges also their axis), seen from the front
// (looking along +Y) and from the side (looking along -X), side by side.
#pragma once

#include <opencv2/core.hpp>

#include "tracker/model/one_joint_sfs.h"

namespace sfsat {

// 1 x 2 panels of panel_px x panel_px pixels with captions; CV_8UC3 BGR.
cv::Mat JointPicture(const OneJointResult& result, int panel_px = 420);

}  // namespace sfsat
