// The output of `sfsat model build` (docs/model_format.md, docs/modeling.md):
// the model directory (core/model/articulated_model_io.h) and beside its files
//   modeling/modeling.json       per joint the estimate in its exercise, its
//                                conditioning, the registration (body motion,
//                                straight-limb rotation, costs) and the joint in
//                                the reference frame before and after the merge;
//                                the body axes, the symmetry residuals, the
//                                cutting planes, points per part, timings,
//                                warnings
//   modeling/config.json         the effective options and the inputs
//   modeling/model.png           the model's points by part with its skeleton
//                                (model_picture.h), the paper's Fig. 8
//   modeling/shape/              the turntable stage (docs/shape_format.md)
//   modeling/joints/<role>/      each exercise (docs/joint_format.md)
// The metrics read it back (metrics/model/model_evaluation.h) through these
// formats only.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/util/status.h"
#include "tracker/model/subject_model.h"

namespace sfsat {

inline constexpr const char* kModelingFormatName = "sfsat-modeling";
inline constexpr int kModelingFormatVersion = 1;

struct SubjectOutputInfo {
  std::string subject_dir;  // recorded in modeling.json and config.json
  nlohmann::json provenance;
  bool binary_ply = true;
};

nlohmann::json ModelingJson(const SubjectModel& subject, const SubjectOutputInfo& info);

// Writes modeling/ and then the model into dir (created when missing); the
// model's completion marker (core/io/output_folder.h) comes last.
Status WriteSubjectModel(const std::string& dir, const SubjectModel& subject,
                         const SubjectModelOptions& options, const SubjectOutputInfo& info);

}  // namespace sfsat
