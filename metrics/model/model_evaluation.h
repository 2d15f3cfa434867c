// Scoring an articulated model (core/model/articulated_model.h) against the
// ground truth of its reference frame (docs/modeling.md "Scores"): the model's
// reference frame is a frame of a sequence with gt/ (the turntable's frame 0 for
// `sfsat model build` and for the oracle model of `sfsat demo`).
//
//  - joints: |estimated - true| centre (mm), from gt/poses.csv at the frame; for
//    hinges the angle between the model's axis and the true one (deg), ignoring
//    the axis's sign (metrics/oracle/oracle_model.h TrueHingeAxis);
//  - end sites: position error (mm) of each end site whose role the skeleton has;
//  - bones: length of each limb bone (shoulder-elbow, elbow-wrist, hip-knee,
//    knee-ankle; the distal end a joint or an end site of the model) against the
//    true length (%);
//  - segmentation: the fraction of model points whose part is the true part,
//    the part label of the nearest vertex of the frame's true mesh; points whose
//    nearest vertex lies within near_joint_m of a vertex of another part (near
//    a joint, where the boundary is a matter of definition) are counted apart;
//  - shape: Chamfer distance of the model's points to the true mesh surface.
//
// Units: millimetres, degrees, percent where named.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/ground_truth/ground_truth.h"
#include "core/model/articulated_model.h"
#include "core/util/status.h"
#include "metrics/shape/shape_metrics.h"
#include "metrics/shape/triangle_mesh.h"

namespace sfsat {

struct ModelEvaluationOptions {
  double near_joint_m = 0.03;
  Status Check() const;
};

struct ModelJointScore {
  std::string role;
  bool hinge = false;
  Eigen::Vector3d error_m = Eigen::Vector3d::Zero();  // estimate - truth
  double centre_error_mm = 0;
  double axis_error_deg = 0;  // hinges
};

struct ModelEndSiteScore {
  std::string role;
  double error_mm = 0;
};

struct ModelBoneScore {
  std::string name;  // "left_upper_arm"
  double length_m = 0, true_length_m = 0;
  double error_percent = 0;  // signed: (length - true) / true
};

struct ModelSegmentationScore {
  double on_true_part = 0;       // fraction, all points
  double on_true_part_far = 0;   // beyond near_joint_m of every true part boundary
  double on_true_part_near = 0;  // within it
  int num_points = 0, num_far = 0, num_near = 0;
  double near_joint_m = 0;           // the options' near_joint_m
  std::vector<double> per_part_far;  // index part id - 1 of the model's part (body parts)
};

struct ModelEvaluation {
  std::vector<ModelJointScore> joints;
  std::vector<ModelEndSiteScore> end_sites;
  std::vector<ModelBoneScore> bones;
  ModelSegmentationScore segmentation;
  ChamferResult chamfer;
  double time_s = 0;
};

// truth: the ground truth tables of the reference frame's sequence; mesh: that
// frame's true surface with part labels.
StatusOr<ModelEvaluation> EvaluateModel(const ArticulatedModel& model, const GroundTruth& truth,
                                        int frame, const TriangleMesh& mesh,
                                        const ModelEvaluationOptions& options = {});

nlohmann::json ModelEvaluationToJson(const ModelEvaluation& e);

// The table: one line per figure, the estimate's column and, when given, the
// comparison model's (the oracle's) beside it.
std::string ModelEvaluationTable(const ModelEvaluation& estimate, const ModelEvaluation* oracle,
                                 const nlohmann::json& symmetry_residuals,
                                 const std::string& title);

}  // namespace sfsat
