#include "renderer/sequence/contact_sheet.h"

#include <opencv2/imgproc.hpp>
#include <string>

#include "core/image/image_io.h"

namespace sfsat {
namespace {

cv::Mat FitWidth(const cv::Mat& image, int max_width, int interpolation) {
  if (image.empty() || image.cols <= max_width) return image;
  const double scale = static_cast<double>(max_width) / image.cols;
  cv::Mat out;
  cv::resize(image, out, cv::Size(), scale, scale, interpolation);
  return out;
}

}  // namespace

cv::Mat MakeSequenceContactSheet(const CameraRig& rig, const std::vector<RenderedView>& views,
                                 int frame, int max_tile_width) {
  std::vector<cv::Mat> tiles;
  std::vector<std::string> captions;
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string cam = i < rig.cameras.size() ? rig.cameras[i].name : std::to_string(i);
    tiles.push_back(FitWidth(views[i].color_bgr, max_tile_width, cv::INTER_AREA));
    captions.push_back(cam + " frame " + std::to_string(frame));
    tiles.push_back(FitWidth(views[i].mask, max_tile_width, cv::INTER_NEAREST));
    captions.push_back(cam + " silhouette");
    tiles.push_back(FitWidth(ColorizeLabels(views[i].labels), max_tile_width, cv::INTER_NEAREST));
    captions.push_back(cam + " parts");
  }
  return MakeContactSheet(tiles, 6, captions);
}

}  // namespace sfsat
