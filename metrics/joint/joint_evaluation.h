// Scoring one joint of `sfsat model joint` (docs/joint_format.md) against the
// exercise sequence's ground truth (what `sfsat eval joint` reports):
//  - the centre error (mm) against the skeleton joint of that role at the
//    reference frame;
//  - hinges: the axis error (deg) against the axis of the true relative motion
//    of the moving part (the part below the joint; for a torso joint such as the
//    spine, the joint's own motion) with respect to its parent part (the torso
//    part), taken at the frame of the largest relative rotation;
//  - the range of motion, estimated and true;
//  - the base motions against the torso's true motion (rotation, and
//    translation at the true joint centre);
//  - the segmentation: the fraction of the reference CSPs on their true part
//    (the part of the nearest vertex of the true mesh: the moving part and the
//    parts below it, or the rest), overall and apart for the points within
//    near_joint_m of the true centre; not for a torso joint, whose two sides
//    the part labels do not separate.
// Metrics read the modeling stage only through its output format.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/ground_truth/ground_truth.h"
#include "core/util/status.h"
#include "metrics/shape/triangle_mesh.h"

namespace sfsat {

struct JointDirectoryFrame {
  int frame = 0;
  Rigid3d base_from_reference, limb_from_reference;
};

struct JointDirectory {
  std::string dir;
  std::string joint;  // role
  std::string kind;   // "ball" or "hinge"
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double range_deg = 0;
  std::vector<int> dropped_frames;
  std::vector<JointDirectoryFrame> frames;  // frames[0] is the reference
  std::vector<Eigen::Vector3d> points_m;    // csps_segmented.ply
  std::vector<int> moving;                  // 1 on the moving part
  nlohmann::json json;                      // joint.json
};

// Reads joint.json and csps_segmented.ply; errors name the file and field.
StatusOr<JointDirectory> ReadJointDirectory(const std::string& dir);

struct JointEvaluation {
  Eigen::Vector3d true_centre_m = Eigen::Vector3d::Zero();
  double centre_error_mm = 0;
  Eigen::Vector3d centre_error_m = Eigen::Vector3d::Zero();  // estimate - truth
  bool hinge = false;
  Eigen::Vector3d true_axis = Eigen::Vector3d::UnitX();
  double axis_error_deg = 0;  // hinges
  double true_range_deg = 0;
  double base_rotation_rms_deg = 0, base_rotation_max_deg = 0;
  double base_translation_rms_mm = 0, base_translation_max_mm = 0;
  // False for a torso joint (the spine): the mesh's part labels do not split
  // the torso.
  bool segmentation_scored = true;
  double points_on_true_part = 0;       // fraction, all points
  double points_on_true_part_far = 0;   // beyond near_joint_m of the true centre
  double points_on_true_part_near = 0;  // within it
  int num_points_far = 0, num_points_near = 0;
  int num_frames = 0;
};

struct JointEvaluationOptions {
  double near_joint_m = 0.03;
};

// reference_mesh: the true surface at the directory's reference frame, with
// part labels.
StatusOr<JointEvaluation> EvaluateJoint(const JointDirectory& estimate, const GroundTruth& gt,
                                        const TriangleMesh& reference_mesh,
                                        const JointEvaluationOptions& options = {});

nlohmann::json JointEvaluationToJson(const JointEvaluation& e, const JointDirectory& estimate);
std::string JointEvaluationTable(const JointEvaluation& e, const JointDirectory& estimate,
                                 const std::string& title);

}  // namespace sfsat
