#include "tracker/model/picture_panel.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace sfsat {

PanelView::PanelView(const Eigen::AlignedBox3d& box, int right_axis, double right_sign, int up_axis,
                     int size_px, int margin_px)
    : right_axis_(right_axis), up_axis_(up_axis), size_px_(size_px), right_sign_(right_sign) {
  const double extent = std::max(box.sizes()[right_axis], box.sizes()[up_axis]) + 1e-9;
  scale_ = (size_px - 2 * margin_px) / extent;
  centre_ = box.center();
}

cv::Point PanelView::Pixel(const Eigen::Vector3d& p) const {
  return cv::Point(
      static_cast<int>(std::lround(size_px_ / 2 +
                                   right_sign_ * scale_ * (p[right_axis_] - centre_[right_axis_]))),
      static_cast<int>(std::lround(size_px_ / 2 - scale_ * (p[up_axis_] - centre_[up_axis_]))));
}

void ClearPanel(cv::Mat panel) { panel.setTo(cv::Scalar(40, 40, 40)); }

void DrawCaption(cv::Mat panel, const std::string& caption) {
  cv::putText(panel, caption, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
}

}  // namespace sfsat
