// Keyframe motion scripts: a YAML format for hand-authored motions, and their
// sampling into per-frame skeleton poses. The format is documented with examples
// in docs/scenarios.md.
//
// Rotation semantics (avatar independent):
//  - A rotation given for a role ("left_elbow") or a named joint is the rotation of
//    that joint's child segment relative to its parent, from the avatar's rest pose,
//    expressed in WORLD-ALIGNED REST AXES: x = the subject's right, y = forward
//    (the subject faces +Y), z = up. The axes travel with the parent segment: if the
//    upper arm is raised, a rotation about x at the elbow still flexes the elbow.
//  - For the joint i with rest world rotation A_i and world-axes rotation D_i, the
//    local rotation of SkeletonPose is A_i^T D_i A_i (core/skeleton/pose_builder.h).
//  - `[x_deg, y_deg, z_deg]` is an intrinsic X-Y-Z Euler rotation,
//    R = Rx(x) * Ry(y) * Rz(z): about x first, then about the rotated y, then about
//    the twice-rotated z. For a limb hanging along -z at rest this reads
//    "flex (x), then swing sideways (y), then roll about the limb's own axis (z)".
//  - Elbows and knees (left_elbow, right_elbow, left_knee, right_knee) take their
//    rotation in axes aligned with their hinge: x is the joint's hinge axis at rest
//    (core/skeleton/hinge_axis.h: world x on avatars whose limbs hang down, the
//    anatomical axis on an avatar in a T-pose), so x alone is a pure flexion on any
//    avatar.
//    `{axis: [ax, ay, az], angle_deg: a}` is a right-hand rotation about an axis.
//  - Examples (limbs hanging at rest): +x at a shoulder or hip swings the limb
//    forward; +x flexes an elbow, -x flexes a knee; +y abducts the left arm / leg and
//    -y the right one; -x at spine / chest bends the trunk forward.
//  - root_rotation_deg rotates the whole body about the skeleton's root joint (world
//    axes); root_translation_m moves the root (world, metres, from its rest place).
//    When the root joint also has a role (usually "pelvis"), its role rotation is
//    applied first: D_root = R(root_rotation) * D(pelvis).
//
// Timing and interpolation:
//  - Keyframes are at `time_s` (seconds) or at `frame` (frame indices; converted with
//    the script's `fps` if it has one, else with the sampling fps). Times strictly
//    increase. `hold_s` / `hold_frames` keep a keyframe's pose for a while.
//  - A channel (role, joint, root translation, root rotation) that a keyframe does not
//    mention keeps its previous value (identity / zero before its first mention), or
//    returns to rest when the keyframe says `rest: true`.
//  - `ease` on a keyframe sets how the motion arrives at it from the previous keyframe:
//    smooth (default; cubic through the neighbours, velocity continuous across keys
//    whose both segments are smooth, zero velocity at the ends and at holds), in_out,
//    in, out, linear. Rotations use slerp-based cubic Bezier curves, translations cubic
//    Bezier curves (scenarios/motion/quaternion_spline.h).
//  - Frame f samples time f / fps. Keyframes are hit exactly at their times; before the
//    first keyframe the first pose holds, after the last the last pose holds.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/skeleton/skeleton.h"
#include "core/util/status.h"
#include "scenarios/motion/quaternion_spline.h"

namespace sfsat {

enum class KeyTimeUnit { kSeconds, kFrames };

struct Keyframe {
  double time = 0.0;          // in KeyframeScript::time_unit
  double hold = 0.0;          // same unit; the pose stays until time + hold
  Ease ease = Ease::kSmooth;  // how the motion arrives here from the previous keyframe
  bool rest = false;          // channels not mentioned return to rest (else carry over)
  // Canonical role -> rotation in world-aligned rest axes.
  std::map<std::string, Eigen::Quaterniond> role_rotations;
  // The skeleton's own joint names -> rotation in world-aligned rest axes.
  std::map<std::string, Eigen::Quaterniond> joint_rotations;
  std::optional<Eigen::Vector3d> root_translation_m;  // world, from the rest place
  std::optional<Eigen::Quaterniond> root_rotation;    // world axes, about the root joint
};

struct KeyframeScript {
  std::string name;
  std::string description;
  std::string source_name;  // file (or scenario field) it was read from, for messages
  KeyTimeUnit time_unit = KeyTimeUnit::kSeconds;
  std::vector<Keyframe> keyframes;

  // At least one keyframe, non-negative holds, times strictly increasing (each after
  // the previous time + hold), canonical role names. Messages name the keyframe.
  Status Check() const;
  // Time of the last keyframe plus its hold, in seconds (fps converts frame units).
  double EndTimeS(double fps) const;
};

// A pose given as rotations in world-aligned rest axes per skeleton joint index
// (joints absent from the map are at rest) and a root translation.
struct WorldAxesPose {
  std::map<int, Eigen::Quaterniond> joint_delta_in_world_axes;
  Eigen::Vector3d root_translation_m = Eigen::Vector3d::Zero();
};

// R = Rx(x) * Ry(y) * Rz(z), degrees (intrinsic X-Y-Z; see above).
Eigen::Quaterniond RotationFromEulerXyzDeg(const Eigen::Vector3d& xyz_deg);
Eigen::Quaterniond RotationFromAxisAngleDeg(const Eigen::Vector3d& axis, double angle_deg);

// Reads a script file. Errors name the file, the keyframe index and the key.
StatusOr<KeyframeScript> ReadKeyframeScript(const std::string& path);
// Parses a script document (a map with `keyframes`). field_prefix is prepended to
// field paths in messages (e.g. "motion.script" when the script is inline).
StatusOr<KeyframeScript> ParseKeyframeScript(const YAML::Node& node, const std::string& source_name,
                                             const std::string& field_prefix = "");

// Samples num_frames frames at fps onto a skeleton (roles resolved through
// Joint::role, names through Joint::name; a role or joint the skeleton lacks is an
// error naming the keyframe).
StatusOr<std::vector<WorldAxesPose>> SampleKeyframeScriptInWorldAxes(const KeyframeScript& script,
                                                                     const Skeleton& skeleton,
                                                                     int num_frames, double fps);
StatusOr<std::vector<SkeletonPose>> SampleKeyframeScript(const KeyframeScript& script,
                                                         const Skeleton& skeleton, int num_frames,
                                                         double fps);

// The SkeletonPose of a world-axes pose: local_i = A_i^T D_i A_i.
SkeletonPose PoseFromWorldAxesPose(const Skeleton& skeleton, const WorldAxesPose& pose);

// The script as JSON (rotations as {axis, angle_deg}), for effective configurations.
nlohmann::json KeyframeScriptToJson(const KeyframeScript& script);

}  // namespace sfsat
