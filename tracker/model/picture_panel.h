// The panels of the modeling stage's pictures (alignment.png, joint.png,
// model.png): an orthographic view of world points in a square panel, the
// box's larger extent over two world axes filling it within a margin, centred
// on the box; a dark background and a caption.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>

namespace sfsat {

class PanelView {
 public:
  // right_sign -1 mirrors the right axis (a view from the other side).
  PanelView(const Eigen::AlignedBox3d& box, int right_axis, double right_sign, int up_axis,
            int size_px, int margin_px = 24);
  cv::Point Pixel(const Eigen::Vector3d& p) const;

 private:
  int right_axis_, up_axis_, size_px_;
  double right_sign_, scale_;
  Eigen::Vector3d centre_;
};

// The dark background of every panel.
void ClearPanel(cv::Mat panel);
// The caption, light grey at the top left.
void DrawCaption(cv::Mat panel, const std::string& caption);

}  // namespace sfsat
