#include "tracker/model/alignment_picture.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "tracker/model/picture_panel.h"

namespace sfsat {

cv::Vec3b FrameColorRgb(int index, int num_frames) {
  // HSV with full saturation and value, hue in [0, 300] degrees.
  const double hue = num_frames > 1 ? 300.0 * index / (num_frames - 1) : 0.0;
  const double h = hue / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h) % 6) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  const auto q = [](double v) { return static_cast<uint8_t>(std::lround(255.0 * v)); };
  return cv::Vec3b(q(r), q(g), q(b));
}

namespace {

struct PointSet {
  std::vector<Eigen::Vector3d> points;
  std::vector<int> frame;  // index into alignment.frames
};

// Draws the points projected on two world axes (right, up) into a panel.
void DrawPanel(const PointSet& set, int right_axis, int up_axis, const Eigen::AlignedBox3d& box,
               const std::string& caption, cv::Mat panel, int num_frames) {
  ClearPanel(panel);
  const int size = panel.cols;
  const PanelView view(box, right_axis, 1.0, up_axis, size);
  // In a fixed shuffled order, so no frame hides the others.
  std::vector<size_t> order(set.points.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937(1));
  for (size_t i : order) {
    const cv::Point pixel = view.Pixel(set.points[i]);
    const int col = pixel.x, row = pixel.y;
    if (col < 0 || row < 0 || col >= size || row >= size) continue;
    const cv::Vec3b rgb = FrameColorRgb(set.frame[i], num_frames);
    panel.at<cv::Vec3b>(row, col) = cv::Vec3b(rgb[2], rgb[1], rgb[0]);
  }
  DrawCaption(panel, caption);
}

}  // namespace

cv::Mat AlignmentPicture(const TurntableAlignment& alignment, int panel_px) {
  const int num_frames = static_cast<int>(alignment.frames.size());
  PointSet before, after;
  Eigen::AlignedBox3d box;
  for (int j = 0; j < num_frames; ++j) {
    const TurntableFrameMotion& f = alignment.frames[j];
    const Rigid3d reference_from_frame = f.frame_from_reference.Inverse();
    for (const ColoredSurfacePoint& csp : f.csps) {
      before.points.push_back(csp.position_in_world);
      before.frame.push_back(j);
      after.points.push_back(reference_from_frame * csp.position_in_world);
      after.frame.push_back(j);
      box.extend(before.points.back());
      box.extend(after.points.back());
    }
  }
  cv::Mat picture(2 * panel_px, 2 * panel_px, CV_8UC3);
  if (box.isEmpty()) {
    picture.setTo(cv::Scalar(40, 40, 40));
    return picture;
  }
  const auto panel = [&](int row, int col) {
    return picture(cv::Rect(col * panel_px, row * panel_px, panel_px, panel_px));
  };
  DrawPanel(before, 0, 1, box, "before alignment, from above (x right, y up)", panel(0, 0),
            num_frames);
  DrawPanel(after, 0, 1, box, "after alignment, from above", panel(0, 1), num_frames);
  DrawPanel(before, 0, 2, box, "before alignment, from the front (x right, z up)", panel(1, 0),
            num_frames);
  DrawPanel(after, 0, 2, box, "after alignment, from the front", panel(1, 1), num_frames);
  // Panel borders and the frame color legend.
  cv::line(picture, cv::Point(panel_px, 0), cv::Point(panel_px, 2 * panel_px),
           cv::Scalar(90, 90, 90));
  cv::line(picture, cv::Point(0, panel_px), cv::Point(2 * panel_px, panel_px),
           cv::Scalar(90, 90, 90));
  for (int j = 0; j < num_frames; ++j) {
    const cv::Vec3b rgb = FrameColorRgb(j, num_frames);
    const int x0 = 8 + j * (2 * panel_px - 16) / std::max(1, num_frames);
    const int x1 = 8 + (j + 1) * (2 * panel_px - 16) / std::max(1, num_frames);
    cv::rectangle(picture, cv::Rect(x0, 2 * panel_px - 10, std::max(1, x1 - x0), 6),
                  cv::Scalar(rgb[2], rgb[1], rgb[0]), cv::FILLED);
  }
  cv::putText(picture, "frames: first (red) to last (magenta)", cv::Point(8, 2 * panel_px - 16),
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
  return picture;
}

}  // namespace sfsat
