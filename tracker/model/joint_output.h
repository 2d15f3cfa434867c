// The output directory of `sfsat model joint` (docs/joint_format.md):
//   joint.json          the joint (kind, centre, axis), its conditioning, the
//                       labels' convergence, counts and timings, and per frame
//                       the two parts' motions from the reference frame
//   motions.csv         the same motions as a table
//   csps_segmented.ply  the reference frame's CSPs colored by part (grey base,
//                       red moving part; label part: 0 base, 1 moving)
//   joint.png           the parts, the limb's swing and the joint
//                       (joint_picture.h)
//   config.json         the effective options and the input
// The metrics read it back (metrics/model/joint_evaluation.h) through this
// format only.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/util/status.h"
#include "tracker/model/one_joint_sfs.h"

namespace sfsat {

inline constexpr const char* kJointFormatName = "sfsat-one-joint";
inline constexpr int kJointFormatVersion = 1;
inline constexpr const char* kJointMotionsCsvHeader =
    "frame,base_aa_x_rad,base_aa_y_rad,base_aa_z_rad,base_t_x_m,base_t_y_m,base_t_z_m,"
    "limb_aa_x_rad,limb_aa_y_rad,limb_aa_z_rad,limb_t_x_m,limb_t_y_m,limb_t_z_m,base_cost,"
    "limb_cost,base_csps,limb_csps";

struct JointOutputInfo {
  std::string joint;     // the role, e.g. "right_elbow"
  std::string sequence;  // recorded in joint.json and config.json
  nlohmann::json provenance;
  bool binary_ply = true;
};

// joint.json's content.
nlohmann::json OneJointJson(const OneJointResult& result, const JointOutputInfo& info);

// Writes every file above into dir (created when missing).
Status WriteOneJoint(const std::string& dir, const OneJointResult& result,
                     const OneJointOptions& options, const JointOutputInfo& info);

}  // namespace sfsat
