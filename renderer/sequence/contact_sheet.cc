#include "renderer/sequence/contact_sheet.h"

#include <algorithm>
#include <array>
#include <string>

#include "core/image/image_io.h"

namespace sfsat {

cv::Mat ColorizePartLabels(const cv::Mat& labels) {
  // BGR, one hue per part; left parts warm, right parts cool, torso gray.
  static const std::array<cv::Vec3b, 10> kPalette = {
      cv::Vec3b(0, 0, 0),       cv::Vec3b(160, 160, 160), cv::Vec3b(0, 0, 230),
      cv::Vec3b(0, 140, 255),   cv::Vec3b(230, 0, 0),     cv::Vec3b(255, 200, 0),
      cv::Vec3b(0, 200, 255),   cv::Vec3b(120, 255, 255), cv::Vec3b(200, 0, 200),
      cv::Vec3b(255, 140, 230)};
  cv::Mat out(labels.size(), CV_8UC3);
  for (int r = 0; r < labels.rows; ++r) {
    const uint8_t* in = labels.ptr<uint8_t>(r);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(r);
    for (int c = 0; c < labels.cols; ++c) {
      o[c] = in[c] < kPalette.size() ? kPalette[in[c]] : cv::Vec3b(255, 255, 255);
    }
  }
  return out;
}

cv::Mat MakeSequenceContactSheet(const CameraRig& rig, const std::vector<RenderedView>& views,
                                 int frame) {
  std::vector<cv::Mat> tiles;
  std::vector<std::string> captions;
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string cam = i < rig.cameras.size() ? rig.cameras[i].name : std::to_string(i);
    const std::string at = " frame " + std::to_string(frame);
    tiles.push_back(views[i].color_bgr);
    captions.push_back(cam + at + " color");
    tiles.push_back(views[i].mask);
    captions.push_back(cam + " silhouette");
    tiles.push_back(ColorizePartLabels(views[i].labels));
    captions.push_back(cam + " parts");
  }
  return MakeContactSheet(tiles, 6, captions, 320);
}

}  // namespace sfsat
