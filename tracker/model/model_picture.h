// The picture of an estimated model (modeling/model.png), as the paper's Fig. 8:
// its points colored by part, its skeleton (bones between joints and end sites,
// white) and joints (green discs), seen from the front (looking along +Y) and
// from the side (looking along -X), side by side.
#pragma once

#include <opencv2/core.hpp>

#include "core/model/articulated_model.h"

namespace sfsat {

// 1 x 2 panels of panel_px x panel_px pixels with captions; CV_8UC3 BGR.
cv::Mat ModelPicture(const ArticulatedModel& model, int panel_px = 420);

}  // namespace sfsat
