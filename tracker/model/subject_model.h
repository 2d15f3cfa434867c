// The human kinematic model from images only (Cheung et al. Part II §2, Fig. 7;
// docs/modeling.md): the body shape from the turntable (turntable_shape.h), one
// joint from each exercise (one_joint_sfs.h), each joint registered into the
// turntable's reference frame (exercise_registration.h), the skeleton merged
// by the symmetry rules (skeleton_merge.h), the refined hull's colored surface
// points cut into parts (part_cutting.h), end sites (limb_end_sites.h), and
// everything assembled into an articulated model (core/model/articulated_model.h)
// with the turntable's frame 0 as reference views.
//
// The exercises are read one at a time through a callback, so that only one
// sequence's images are in memory at once. Proximal joints (shoulders, hips)
// come before the elbows and knees, whose registration turns the straight limb
// about them.
//
// Reads only images, masks and calibration (never gt/). World metres of the
// model's reference frame (the turntable's frame 0).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/model/articulated_model.h"
#include "core/util/status.h"
#include "tracker/model/exercise_registration.h"
#include "tracker/model/limb_end_sites.h"
#include "tracker/model/one_joint_sfs.h"
#include "tracker/model/part_cutting.h"
#include "tracker/model/skeleton_merge.h"
#include "tracker/model/turntable_input.h"
#include "tracker/model/turntable_shape.h"

namespace sfsat {

struct SubjectModelOptions {
  // The turntable stage, its refined hull keeping voxels that at most 2 of the
  // views miss: one hole in one silhouette (real masks have them) would
  // otherwise carve a tunnel through the body, and the model's surface with it.
  TurntableShapeOptions shape = [] {
    TurntableShapeOptions s;
    s.refinement.max_missed_views = 2;
    return s;
  }();
  OneJointOptions joint;
  ExerciseRegistrationOptions registration;
  PartCuttingOptions cutting;
  EndSiteOptions end_sites;
  // The two symmetry rules of the merge (off: the joints as registered).
  bool symmetry = true;
  // Beyond the paper: the spine joint from the waist exercise (calib_waist) and a
  // trunk segment above it (torso_spine, core/model/articulated_model.h
  // TrunkSegmentBodyModelStructure): the torso points above the horizontal
  // plane through the spine joint turn about it; 25 DOF instead of 22.
  bool waist = true;

  Status Check() const;

  // The configuration keys (core/io/option_fields.h).
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    using O = SubjectModelOptions;
    v.Group("shape", &O::shape);
    v.Group("joint", &O::joint);
    v.Group("registration", &O::registration);
    v.Group("cutting", &O::cutting);
    v.Group("end_sites", &O::end_sites);
    v.Field("symmetry", &O::symmetry, "",
            "equal shoulder and hip heights, averaged upper arm and thigh lengths");
    v.Field("waist", &O::waist, "",
            "the spine joint from calib_waist and a trunk segment above it (25 DOF)");
  }
};

// The modeling protocol's exercise of a joint: "calib_<role>", "calib_waist" for
// the spine.
std::string ExerciseSequenceName(const std::string& role);
// The joints a build estimates, in processing order (proximal first; the spine
// last when options.waist).
std::vector<std::string> SubjectJointRoles(const SubjectModelOptions& options);
JointKind KindOfJointRole(const std::string& role);

struct SubjectJoint {
  std::string role;
  OneJointResult estimate;  // in the exercise's own frame 0
  ExerciseRegistration registration;
};

struct SubjectModel {
  ArticulatedModel model;
  TurntableShape shape;
  std::vector<SubjectJoint> joints;  // in processing order (proximal first)
  SkeletonJoints registered;         // before the merge
  SkeletonJoints merged;             // the model's
  BodyAxes axes;
  SymmetryResiduals symmetry;
  PartCutting cutting;
  std::vector<std::string> warnings;
  double shape_time_s = 0, joints_time_s = 0, merge_time_s = 0, total_time_s = 0;
};

struct SubjectModelInputs {
  TurntableInput turntable;
  std::string turntable_sequence;  // recorded in the provenance
  // The exercise of a limb joint role, read when it is needed.
  std::function<StatusOr<TurntableInput>(const std::string& role)> read_exercise;
};

using SubjectProgress = std::function<void(const std::string& message)>;

StatusOr<SubjectModel> BuildSubjectModel(const SubjectModelInputs& inputs,
                                         const SubjectModelOptions& options,
                                         const SubjectProgress& progress = nullptr);

}  // namespace sfsat
