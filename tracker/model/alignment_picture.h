// The picture of a turntable alignment (alignment.png, docs/shape_format.md):
// the CSPs of every frame, colored by frame, before alignment (each frame's
// CSPs where they were seen, so the turn shows as a fan) and after (mapped
// into the reference frame by M_j^-1, so a good alignment shows one body), from
// above (looking down world -Z) and from the front (looking along +Y), side by
// side: a user sees at a glance whether it worked (as the paper's Fig. 4).
#pragma once

#include <opencv2/core.hpp>

#include "tracker/model/turntable_alignment.h"

namespace sfsat {

// A frame's color in the picture and in csps_aligned.ply: hues from red
// (the reference) to magenta (the last frame); RGB 8-bit.
cv::Vec3b FrameColorRgb(int index, int num_frames);

// 2 x 2 panels of panel_px x panel_px pixels with captions; CV_8UC3 BGR.
cv::Mat AlignmentPicture(const TurntableAlignment& alignment, int panel_px = 420);

}  // namespace sfsat
