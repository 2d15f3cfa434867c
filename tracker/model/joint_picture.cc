#include "tracker/model/joint_picture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>

#include "tracker/model/alignment_picture.h"
#include "tracker/model/picture_panel.h"

namespace sfsat {
namespace {

struct Dot {
  Eigen::Vector3d position;
  cv::Scalar bgr;
};

void DrawPanel(const std::vector<Dot>& dots, const JointEstimate& joint, int right_axis,
               double right_sign, const Eigen::AlignedBox3d& box, const std::string& caption,
               cv::Mat panel) {
  ClearPanel(panel);
  const PanelView view(box, right_axis, right_sign, 2, panel.cols);
  const auto pixel = [&](const Eigen::Vector3d& p) { return view.Pixel(p); };
  for (const Dot& d : dots) cv::circle(panel, pixel(d.position), 1, d.bgr, cv::FILLED);
  const cv::Scalar green(60, 220, 60);
  if (joint.kind == JointKind::kHinge) {
    cv::line(panel, pixel(joint.centre_m - 0.15 * joint.axis),
             pixel(joint.centre_m + 0.15 * joint.axis), green, 1, cv::LINE_AA);
  }
  cv::circle(panel, pixel(joint.centre_m), 5, green, cv::FILLED, cv::LINE_AA);
  DrawCaption(panel, caption);
}

}  // namespace

cv::Mat JointPicture(const OneJointResult& result, int panel_px) {
  std::vector<Dot> dots;
  Eigen::AlignedBox3d box;
  for (size_t i = 0; i < result.reference_points.size(); ++i) {
    const Eigen::Vector3d& p = result.reference_points[i].position_in_world;
    dots.push_back({p, result.moving[i] ? cv::Scalar(40, 40, 220) : cv::Scalar(150, 150, 150)});
    box.extend(p);
  }
  // The moving points of the reference carried by each frame's motion relative
  // to the base: where the limb was in that frame, in the reference frame.
  const int n = static_cast<int>(result.frames.size());
  for (int j = 1; j < n; ++j) {
    const OneJointFrame& f = result.frames[j];
    const Rigid3d relative = f.base_from_reference.Inverse() * f.limb_from_reference;
    const cv::Vec3b rgb = FrameColorRgb(j, n);
    for (size_t i = 0; i < result.reference_points.size(); i += 2) {
      if (!result.moving[i]) continue;
      const Eigen::Vector3d p = relative * result.reference_points[i].position_in_world;
      dots.push_back({p, cv::Scalar(rgb[2], rgb[1], rgb[0])});
      box.extend(p);
    }
  }
  box.extend(result.joint.centre_m);
  cv::Mat picture(panel_px, 2 * panel_px, CV_8UC3);
  DrawPanel(dots, result.joint, 0, 1.0, box, "front (along +Y): base grey, limb per frame",
            picture(cv::Rect(0, 0, panel_px, panel_px)));
  DrawPanel(dots, result.joint, 1, -1.0, box, "side (along -X): joint green",
            picture(cv::Rect(panel_px, 0, panel_px, panel_px)));
  return picture;
}

}  // namespace sfsat
