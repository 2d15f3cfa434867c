// The canonical body: joint roles and the tracker's rigid parts.
//
// Roles are avatar-independent joint names; every avatar maps them to its own
// joints (a role map). The tracker's default model follows the paper: 9 rigid
// parts and 8 joints (shoulders and hips 3 DOF, elbows and knees 1 DOF) plus a
// 6-DOF torso: 22 DOF.
//
// Part ids are also the values of the part-label images (0 = background):
//   1 torso (pelvis, spine, chest, neck, head, clavicles)
//   2 left_upper_arm   3 left_lower_arm (incl. hand)
//   4 right_upper_arm  5 right_lower_arm
//   6 left_thigh       7 left_shin (incl. foot)
//   8 right_thigh      9 right_shin
// A skeleton joint belongs to the part of its nearest ancestor-or-self joint
// whose role starts a part (left_shoulder starts left_upper_arm, left_elbow
// starts left_lower_arm, left_hip starts left_thigh, left_knee starts left_shin,
// likewise right); every other joint belongs to the torso.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/skeleton/skeleton.h"

namespace sfsat {

// Every canonical role, in parents-first order.
inline const std::vector<std::string>& CanonicalRoles() {
  static const std::vector<std::string> kRoles = {
      "pelvis",         "spine",         "chest",       "neck",       "head",
      "left_clavicle",  "left_shoulder", "left_elbow",  "left_wrist", "right_clavicle",
      "right_shoulder", "right_elbow",   "right_wrist", "left_hip",   "left_knee",
      "left_ankle",     "left_toe",      "right_hip",   "right_knee", "right_ankle",
      "right_toe"};
  return kRoles;
}
bool IsCanonicalRole(std::string_view role);

enum class BodyPart : int {
  kBackground = 0,
  kTorso = 1,
  kLeftUpperArm = 2,
  kLeftLowerArm = 3,
  kRightUpperArm = 4,
  kRightLowerArm = 5,
  kLeftThigh = 6,
  kLeftShin = 7,
  kRightThigh = 8,
  kRightShin = 9,
};
constexpr int kNumBodyParts = 9;  // excluding background

struct PartInfo {
  BodyPart part;
  const char* name;       // "left_upper_arm"
  const char* root_role;  // joint that attaches it to its parent ("" for torso)
  const char* end_role;   // joint at its far end ("left_elbow"; "" for torso)
  BodyPart parent;        // kBackground for the torso
};
// The 9 parts, indexed by part id - 1.
const std::array<PartInfo, kNumBodyParts>& PartTable();
const PartInfo& GetPartInfo(BodyPart part);
std::string_view PartName(BodyPart part);

// The tracker's joints (paper default): role, child part, DOF (3 ball, 1 hinge).
struct TrackerJointInfo {
  const char* role;  // "left_shoulder"
  BodyPart child;
  int dof;
};
const std::array<TrackerJointInfo, 8>& TrackerJointTable();

// Trunk segments (beyond the paper; articulated_model.h TrunkSegmentBodyModelStructure):
// the torso split at torso joints of the skeleton (roles "spine", "chest"), bottom
// up. Part 1 keeps the region below the first split; each segment is a part named
// "torso_<role>" that turns about its joint with a 3-DOF ball joint of that role,
// the last one carries the arms. Segment ids count up from 10 in order. Label
// images and the ground truth's part tables keep the 9 parts; the ground truth's
// motion of a segment is that of the skeleton joint with its role.
inline constexpr int kFirstTrunkSegmentPartId = 10;
std::string TrunkSegmentPartName(std::string_view role);  // "torso_spine"
// The role of a trunk segment's part name ("torso_spine" -> "spine"); "" for any
// other name.
std::string TrunkSegmentRole(std::string_view part_name);

// Part of every joint of a skeleton, by the rule above.
std::vector<BodyPart> JointParts(const Skeleton& skeleton);

}  // namespace sfsat
