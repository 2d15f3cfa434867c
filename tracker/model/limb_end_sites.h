// End sites of the estimated model (docs/model_format.md `end_sites`): points
// carried by a part that are not joints, placed from the cut surface points
// (part_cutting.h) and the joints, in the model's reference frame:
//  - wrist: on the forearm's long axis (its points' principal direction, from
//    the elbow), at wrist_fraction of the extent from the elbow to the tip of
//    the hand: the forearm and hand lengths of a standard body are 0.146 and
//    0.108 of stature (Drillis and Contini), so the wrist lies at 0.575;
//  - ankle: on the shin's axis (from the knee to the middle of the shin's
//    points above the foot) at ankle_height_fraction of the subject's height
//    above the sole (0.039 of stature);
//  - head: above the middle of the neck, at head_height_fraction of the
//    subject's height (the base of the skull, 0.875 of stature).
// Stature is the extent of all points along the up axis. These are standard
// proportions, not measurements of the subject: `sfsat eval model` reports how
// far they are from the truth.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/model/articulated_model.h"
#include "core/util/status.h"
#include "tracker/model/skeleton_merge.h"

namespace sfsat {

struct EndSiteOptions {
  double wrist_fraction = 0.575;
  double ankle_height_fraction = 0.039;
  double head_height_fraction = 0.875;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = EndSiteOptions;
    v.Field("wrist_fraction", &O::wrist_fraction, "",
            "the wrist lies this fraction of the way from the elbow to the hand's tip");
    v.Field("ankle_height_fraction", &O::ankle_height_fraction, "",
            "the ankle lies this fraction of the stature above the sole");
    v.Field("head_height_fraction", &O::head_height_fraction, "",
            "the head end site lies this fraction of the stature above the sole");
  }
};

// End sites "left_wrist", "right_wrist", "left_ankle", "right_ankle", "head";
// a part without points gives none (and a message in *warnings).
StatusOr<std::vector<ModelEndSite>> EstimateEndSites(const std::vector<Eigen::Vector3d>& points,
                                                     const std::vector<int>& part_ids,
                                                     const SkeletonJoints& joints,
                                                     const BodyAxes& axes,
                                                     const EndSiteOptions& options,
                                                     std::vector<std::string>* warnings);

}  // namespace sfsat
