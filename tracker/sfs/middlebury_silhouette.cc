#include "tracker/sfs/middlebury_silhouette.h"

#include <opencv2/imgproc.hpp>
#include <vector>

namespace sfsat {

cv::Mat MiddleburySilhouette(const cv::Mat& bgr, const MiddleburySilhouetteOptions& options) {
  CV_Assert(bgr.type() == CV_8UC3);
  std::vector<cv::Mat> channels;
  cv::split(bgr, channels);
  cv::Mat brightest = cv::max(cv::max(channels[0], channels[1]), channels[2]);
  cv::Mat mask;
  cv::compare(brightest, options.threshold * 255.0, mask, cv::CMP_GT);
  auto disc = [](int r) {
    return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
  };
  if (options.dilate_px > 0) {
    cv::dilate(mask, mask, disc(options.dilate_px), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  }
  if (options.erode_px > 0) {
    // Outside the image counts as foreground so the border does not eat the object.
    cv::erode(mask, mask, disc(options.erode_px), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 255);
  }
  return mask;
}

}  // namespace sfsat
