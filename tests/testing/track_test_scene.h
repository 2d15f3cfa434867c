// A small tracked scene with known answers for the tracking metrics tests: a body
// skeleton with arbitrary rest frames moved through random poses (rigid torso,
// random shoulders and hips, elbows and knees about a fixed local hinge axis), its
// ground truth computed as the renderer does (ComputeGroundTruthFrame), and a
// TrackResult built independently of that ground truth: the model is taken at a
// reference frame as the oracle model builder does, the state vector from the
// skeleton's pose (torso rotation and pivot translation, ball joints' relative
// rotations, hinge angles from the script), and the part motions and joint
// positions from the tracker's kinematic chain. So a correct evaluation scores it
// zero; conventions that drift (reference frame, joint angle frame, hinge sign,
// pivot) do not.
#pragma once

#include <algorithm>
#include <array>
#include <random>
#include <string>
#include <vector>

#include "core/geometry/rotation.h"
#include "core/ground_truth/ground_truth.h"
#include "core/model/kinematic_chain.h"
#include "core/skeleton/body_model.h"
#include "core/track/track_result.h"

namespace sfsat::testing {

struct TrackScene {
  GroundTruth gt;
  ArticulatedModel model;
  TrackResult track;
  int reference_frame = 0;
  // Per frame: the state vector, from which track.frames are built.
  std::vector<std::vector<double>> states;
};

inline Skeleton TrackSceneSkeleton(std::mt19937* rng) {
  std::normal_distribution<double> n;
  struct Spec {
    const char* name;
    int parent;
    const char* role;
    Eigen::Vector3d t;
  };
  const Spec specs[] = {
      {"root", -1, "", {0.1, 0.2, 0}},
      {"pelvis", 0, "pelvis", {0, 0, 0.95}},
      {"chest", 1, "chest", {0, 0, 0.35}},
      {"head", 2, "head", {0, 0, 0.3}},
      {"l_shoulder", 2, "left_shoulder", {-0.2, 0, 0.2}},
      {"l_elbow", 4, "left_elbow", {-0.28, 0.01, 0}},
      {"l_wrist", 5, "left_wrist", {-0.25, 0, 0.02}},
      {"r_shoulder", 2, "right_shoulder", {0.2, 0, 0.2}},
      {"r_elbow", 7, "right_elbow", {0.28, 0, 0.01}},
      {"r_wrist", 8, "right_wrist", {0.25, 0.02, 0}},
      {"l_hip", 1, "left_hip", {-0.1, 0, -0.05}},
      {"l_knee", 10, "left_knee", {0, 0.01, -0.42}},
      {"l_ankle", 11, "left_ankle", {0.02, 0, -0.42}},
      {"r_hip", 1, "right_hip", {0.1, 0, -0.05}},
      {"r_knee", 13, "right_knee", {0, -0.01, -0.42}},
      {"r_ankle", 14, "right_ankle", {0, 0.02, -0.42}},
  };
  std::vector<Joint> joints;
  for (const Spec& s : specs) {
    Joint j;
    j.name = s.name;
    j.parent = s.parent;
    j.role = s.role;
    // Arbitrary rest frames: joint frames are not world-aligned in real avatars.
    j.parent_from_joint_rest =
        Rigid3d(Eigen::Quaterniond(n(*rng), n(*rng), n(*rng), n(*rng)).normalized(), s.t);
    joints.push_back(j);
  }
  // Place the rest translations in world terms: t above is meant in the parent's
  // world axes, so undo the parent's rest rotation.
  Skeleton skeleton(joints);
  const std::vector<Rigid3d> rest_rotations = skeleton.WorldFromJointRest();
  for (size_t i = 1; i < joints.size(); ++i) {
    joints[i].parent_from_joint_rest.translation =
        rest_rotations[joints[i].parent].rotation.conjugate() * specs[i].t;
  }
  return Skeleton(joints);
}

inline Eigen::Quaterniond RandomRotation(std::mt19937* rng, double max_angle_rad) {
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(-max_angle_rad, max_angle_rad);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(u(*rng), axis));
}

inline TrackScene MakeTrackScene(int num_frames, int reference_frame = 2, unsigned seed = 11) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n;
  TrackScene scene;
  reference_frame = std::min(reference_frame, num_frames - 1);
  scene.reference_frame = reference_frame;
  const Skeleton skeleton = TrackSceneSkeleton(&rng);
  const int num_joints = skeleton.num_joints();
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();
  const char* hinge_roles[] = {"left_elbow", "right_elbow", "left_knee", "right_knee"};
  std::vector<Eigen::Vector3d> hinge_local_axis;  // per hinge role, joint's own frame
  for (int k = 0; k < 4; ++k) {
    hinge_local_axis.push_back(Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
  }
  std::vector<SkeletonPose> poses;
  std::vector<std::array<double, 4>> hinge_angles;
  for (int f = 0; f < num_frames; ++f) {
    SkeletonPose pose = SkeletonPose::Rest(num_joints);
    pose.root_translation = Eigen::Vector3d(0.3 * n(rng), 0.3 * n(rng), 0.05 * n(rng));
    pose.local_rotations[0] = RandomRotation(&rng, 0.5);
    pose.local_rotations[1] = RandomRotation(&rng, 0.5);
    for (const char* role : {"left_shoulder", "right_shoulder", "left_hip", "right_hip"}) {
      pose.local_rotations[skeleton.FindRole(role)] = RandomRotation(&rng, 1.2);
    }
    std::array<double, 4> angles;
    for (int k = 0; k < 4; ++k) {
      angles[k] = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
      pose.local_rotations[skeleton.FindRole(hinge_roles[k])] =
          Eigen::Quaterniond(Eigen::AngleAxisd(angles[k], hinge_local_axis[k]));
    }
    poses.push_back(pose);
    hinge_angles.push_back(angles);
  }

  // Ground truth, as the renderer writes it.
  scene.gt.skeleton = skeleton;
  scene.gt.reference_pose = SkeletonPose::Rest(num_joints);
  std::vector<std::vector<Rigid3d>> world(num_frames);
  for (int f = 0; f < num_frames; ++f) {
    world[f] = skeleton.WorldFromJoint(poses[f]);
    scene.gt.frames.push_back(ComputeGroundTruthFrame(skeleton, world[f], rest));
  }

  // The model, at the reference frame (as metrics/oracle builds it).
  const int r = reference_frame;
  const std::vector<Rigid3d>& wr = world[r];
  const auto at = [&](const char* role) { return skeleton.FindRole(role); };
  ArticulatedModel model = DefaultBodyModelStructure();
  for (ModelJoint& joint : model.joints) {
    const int j = skeleton.FindRole(joint.role);
    joint.position_in_reference_m = wr[j].translation;
    if (joint.type == JointType::kHinge) {
      int k = 0;
      while (joint.role != hinge_roles[k]) ++k;
      const int parent = skeleton.joint(j).parent;
      // The local axis in world at rest, moved by the parent part's motion to frame r.
      const Eigen::Quaterniond parent_motion =
          wr[parent].rotation * rest[parent].rotation.conjugate();
      joint.hinge_axis_in_reference =
          (parent_motion * (rest[j].rotation * hinge_local_axis[k])).normalized();
    }
  }
  const std::pair<const char*, int> end_sites[] = {{"pelvis", 1},     {"head", 1},
                                                   {"left_wrist", 3}, {"right_wrist", 5},
                                                   {"left_ankle", 7}, {"right_ankle", 9}};
  for (const auto& [role, part] : end_sites) {
    model.end_sites.push_back({role, part, wr[at(role)].translation});
  }
  model.torso_pivot_in_reference_m = wr[at("pelvis")].translation;
  nlohmann::json reference = nlohmann::json::array();
  for (int p = 1; p <= kNumBodyParts; ++p) {
    const Rigid3d& m = scene.gt.frames[r].part_motion[p - 1];
    reference.push_back(
        {{"part", p},
         {"q_wxyz", {m.rotation.w(), m.rotation.x(), m.rotation.y(), m.rotation.z()}},
         {"t_m", {m.translation.x(), m.translation.y(), m.translation.z()}}});
  }
  model.provenance = {{"builder", "test"}, {"reference_part_motions", reference}};
  scene.model = model;

  // The state per frame, from the pose (not from the ground-truth tables).
  const int pelvis = at("pelvis");
  const Eigen::Quaterniond torso_motion_r = wr[pelvis].rotation * rest[pelvis].rotation.conjugate();
  StatusOr<KinematicChain> chain = KinematicChain::FromModel(model);
  scene.track = TrackResultForModel(model, "model", "sequence");
  for (int f = 0; f < num_frames; ++f) {
    std::vector<double> state(model.NumDof(), 0.0);
    const Eigen::Quaterniond torso_rotation =
        world[f][pelvis].rotation * wr[pelvis].rotation.conjugate();
    const Eigen::Vector3d aa = AngleAxisFromQuaternion(torso_rotation);
    const Eigen::Vector3d t = world[f][pelvis].translation - wr[pelvis].translation;
    for (int k = 0; k < 3; ++k) {
      state[k] = aa[k];
      state[3 + k] = t[k];
    }
    const std::vector<DofBlock> layout = model.DofLayout();
    for (size_t b = 1; b < layout.size(); ++b) {
      const ModelJoint& joint = model.joints[b - 1];
      const int j = skeleton.FindRole(joint.role);
      if (joint.type == JointType::kHinge) {
        int k = 0;
        while (joint.role != hinge_roles[k]) ++k;
        state[layout[b].offset] = hinge_angles[f][k] - hinge_angles[r][k];
      } else {
        // Shoulders and hips hang off the rigid torso: their rotation relative to the
        // torso, from rest, is R_j(rest) R_local R_j(rest)^-1; relative to the
        // reference frame and in its axes, conjugated by the torso's motion to r.
        const auto from_rest = [&](int frame) {
          return rest[j].rotation * poses[frame].local_rotations[j] * rest[j].rotation.conjugate();
        };
        const Eigen::Quaterniond q =
            torso_motion_r * from_rest(f) * from_rest(r).conjugate() * torso_motion_r.conjugate();
        const Eigen::Vector3d joint_aa = AngleAxisFromQuaternion(q);
        for (int k = 0; k < 3; ++k) state[layout[b].offset + k] = joint_aa[k];
      }
    }
    scene.states.push_back(state);
    TrackFrameRecord record;
    record.frame = f;
    record.state = state;
    record.part_motions = PartTransformsRigid3d(*chain, state);
    for (const ModelJoint& joint : model.joints) {
      const int child = model.FindPart(joint.child_part_id);
      const int parent = model.FindPart(model.parts[child].parent_id);
      record.joint_positions.push_back(record.part_motions[parent] * joint.position_in_reference_m);
    }
    for (const ModelEndSite& site : model.end_sites) {
      record.joint_positions.push_back(record.part_motions[model.FindPart(site.part_id)] *
                                       site.position_in_reference_m);
    }
    record.total_ms = 80 + f;
    record.prepare_ms = 1;
    record.sfs_ms = 30 + 2 * f;
    record.align_ms = 49 - f;
    record.lm_iterations = 10 + f;
    scene.track.frames.push_back(record);
  }
  return scene;
}

// Recomputes a frame's part motions and positions from a (changed) state.
inline void SetState(const ArticulatedModel& model, const std::vector<double>& state,
                     TrackFrameRecord* record) {
  StatusOr<KinematicChain> chain = KinematicChain::FromModel(model);
  record->state = state;
  record->part_motions = PartTransformsRigid3d(*chain, state);
  record->joint_positions.clear();
  for (const ModelJoint& joint : model.joints) {
    const int child = model.FindPart(joint.child_part_id);
    const int parent = model.FindPart(model.parts[child].parent_id);
    record->joint_positions.push_back(record->part_motions[parent] * joint.position_in_reference_m);
  }
  for (const ModelEndSite& site : model.end_sites) {
    record->joint_positions.push_back(record->part_motions[model.FindPart(site.part_id)] *
                                      site.position_in_reference_m);
  }
}

}  // namespace sfsat::testing
