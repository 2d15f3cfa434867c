// The oracle articulated model (in place of Cheung et al. Part II §2, human
// modeling): a model built from ground truth, so that tracking error can be
// measured apart from modeling error.
//
// From a sequence whose frame shows the subject near its reference pose (the
// turntable sequence's frame 0), BuildOracleModel writes into an ArticulatedModel
// (core/model/articulated_model.h):
//  - surface points sampled on gt/mesh_reference.ply, area-weighted, about one per
//    spacing_m x spacing_m of surface (fixed seed), with the part label of the
//    nearest triangle corner, moved by the true rigid part motions from the
//    reference pose to that frame; colored by the reference images where they are
//    visible (gt/depth decides), else by the mesh's interpolated vertex colors;
//  - the paper's 9 parts and 8 joints (DefaultBodyModelStructure), with trunk
//    segments when trunk_joints asks for them, joint centres at the true joint
//    positions of that frame, the torso pivot at the pelvis;
//  - hinge axes (elbows, knees): the motion scripts flex these joints about world
//    +X at the rest pose, in the parent joint's motion (core/skeleton/pose_builder.h),
//    so the axis is R(world_from_parent_joint(frame)) R(world_from_parent_joint(rest))^-1 X.
//    A knee flexes with a negative angle, an elbow with a positive one;
//  - that frame's images, masks and calibration as the reference views.
// The model's reference frame is the world at that frame. This code reads gt/, so
// it lives in metrics; the tracker only ever reads the written model.
#pragma once

#include <string>
#include <vector>

#include "core/ground_truth/ground_truth.h"
#include "core/model/articulated_model.h"
#include "core/util/status.h"

namespace sfsat {

struct OracleModelOptions {
  // Target spacing of the surface points (metres): about one point per spacing^2
  // of surface. Smaller is denser (more accurate forward term, slower tracking).
  double spacing_m = 0.005;
  // Seed of the area-weighted sampler.
  unsigned seed = 1;
  // Point colors from the reference images (the mean over the views that see the
  // point, by the true depth maps) instead of the mesh's albedo. The images are
  // shaded, so albedo would bias the color term; a model built from images (the
  // paper's) has image colors too.
  bool colors_from_images = true;
  // Trunk segments (body_model.h, core/model/articulated_model.h
  // TrunkSegmentBodyModelStructure; beyond the paper): the torso split at these
  // torso joints of the skeleton, bottom up (e.g. {"spine", "chest"}), each segment
  // on a ball joint at the true joint centre, 3 DOF more per segment. A torso point
  // belongs to the highest segment whose joint it lies at or above, at the avatar's
  // rest pose (the point taken there by the pelvis motion; the procedural avatar
  // skins its trunk by height the same way). Empty: the paper's rigid torso, 22 DOF.
  std::vector<std::string> trunk_joints;

  Status Check() const;
};

StatusOr<ArticulatedModel> BuildOracleModel(const std::string& sequence_dir, int frame,
                                            const OracleModelOptions& options);

// The true hinge axis of skeleton joint j at a frame (see the top): world +X at
// the rest pose, carried by the motion of j's parent joint. Unit.
Eigen::Vector3d TrueHingeAxis(const Skeleton& skeleton, const GroundTruthFrame& truth, int j);
// The signature of the issue: options with the given spacing.
StatusOr<ArticulatedModel> BuildOracleModel(const std::string& sequence_dir, int frame,
                                            double spacing_m);

}  // namespace sfsat
