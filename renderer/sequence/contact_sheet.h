// The contact sheet: one PNG per sequence that shows, for a chosen frame, every
// camera's color image, silhouette and part labels side by side, so a person can
// check a rendered sequence at a glance.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/camera/rig.h"
#include "renderer/render/frame_renderer.h"

namespace sfsat {

// Tiles (color, silhouette, colorized part labels) of every camera, two cameras
// per row, each tile scaled to at most `max_tile_width` pixels, captioned with
// camera and frame.
cv::Mat MakeSequenceContactSheet(const CameraRig& rig, const std::vector<RenderedView>& views,
                                 int frame, int max_tile_width = 320);

}  // namespace sfsat
