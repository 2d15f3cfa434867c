// Silhouettes of the Middlebury dino / temple images (dark background), by the
// recipe in their README: threshold at 0.19 (colors in [0, 1]), dilate by 10
// pixels, erode by 7 (a closing that also grows the silhouette by ~3 pixels, so
// dark shadows on the object are kept: conservative for visual hulls).
#pragma once

#include <opencv2/core.hpp>

namespace sfsat {

struct MiddleburySilhouetteOptions {
  // A pixel is foreground when its brightest channel exceeds this (in [0, 1]).
  // The brightest channel rather than gray keeps saturated dark colors.
  double threshold = 0.19;
  int dilate_px = 10;  // radius of the disc dilated with
  int erode_px = 7;    // radius of the disc eroded with
};

// bgr: CV_8UC3. Returns CV_8UC1 0 / 255.
cv::Mat MiddleburySilhouette(const cv::Mat& bgr, const MiddleburySilhouetteOptions& options = {});

}  // namespace sfsat
