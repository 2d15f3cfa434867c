#include "tracker/model/model_picture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "tracker/model/alignment_picture.h"
#include "tracker/model/picture_panel.h"

namespace sfsat {
namespace {

struct Bone {
  Eigen::Vector3d from, to;
};

void DrawPanel(const ArticulatedModel& model, const std::vector<Bone>& bones, int right_axis,
               double right_sign, const Eigen::AlignedBox3d& box, const std::string& caption,
               cv::Mat panel) {
  ClearPanel(panel);
  const PanelView view(box, right_axis, right_sign, 2, panel.cols);
  const auto pixel = [&](const Eigen::Vector3d& p) { return view.Pixel(p); };
  const int num_parts = static_cast<int>(model.parts.size());
  for (size_t i = 0; i < model.points.size(); i += 2) {
    const ModelPoint& p = model.points[i];
    const cv::Vec3b rgb = FrameColorRgb(std::max(0, model.FindPart(p.part_id)), num_parts);
    cv::circle(panel, pixel(p.position_in_reference_m), 1, cv::Scalar(rgb[2], rgb[1], rgb[0]),
               cv::FILLED);
  }
  for (const Bone& b : bones) {
    cv::line(panel, pixel(b.from), pixel(b.to), cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
  for (const ModelJoint& j : model.joints) {
    cv::circle(panel, pixel(j.position_in_reference_m), 4, cv::Scalar(60, 220, 60), cv::FILLED,
               cv::LINE_AA);
  }
  for (const ModelEndSite& s : model.end_sites) {
    cv::circle(panel, pixel(s.position_in_reference_m), 3, cv::Scalar(60, 200, 230), cv::FILLED,
               cv::LINE_AA);
  }
  DrawCaption(panel, caption);
}

}  // namespace

cv::Mat ModelPicture(const ArticulatedModel& model, int panel_px) {
  Eigen::AlignedBox3d box;
  for (const ModelPoint& p : model.points) box.extend(p.position_in_reference_m);
  // A bone from each joint to the joint (or end sites) of its child part, and
  // from the torso pivot to every joint on the torso.
  std::vector<Bone> bones;
  for (const ModelJoint& j : model.joints) {
    const int parent = model.parts[model.FindPart(j.child_part_id)].parent_id;
    const int parent_joint = model.FindJointOfPart(parent);
    const Eigen::Vector3d from = parent_joint >= 0
                                     ? model.joints[parent_joint].position_in_reference_m
                                     : model.torso_pivot_in_reference_m;
    bones.push_back({from, j.position_in_reference_m});
    box.extend(j.position_in_reference_m);
  }
  for (const ModelEndSite& s : model.end_sites) {
    const int joint = model.FindJointOfPart(s.part_id);
    const Eigen::Vector3d from =
        joint >= 0 ? model.joints[joint].position_in_reference_m : model.torso_pivot_in_reference_m;
    bones.push_back({from, s.position_in_reference_m});
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  cv::Mat picture(panel_px, 2 * panel_px, CV_8UC3);
  DrawPanel(model, bones, 0, 1.0, box, "front (along +Y): points by part, skeleton",
            picture(cv::Rect(0, 0, panel_px, panel_px)));
  DrawPanel(model, bones, 1, -1.0, box, "side (along -X): joints green, end sites yellow",
            picture(cv::Rect(panel_px, 0, panel_px, panel_px)));
  return picture;
}

}  // namespace sfsat
