#include "core/skeleton/body_model.h"

#include <algorithm>
#include <cassert>

namespace sfsat {

bool IsCanonicalRole(std::string_view role) {
  const std::vector<std::string>& roles = CanonicalRoles();
  return std::find(roles.begin(), roles.end(), role) != roles.end();
}

const std::array<PartInfo, kNumBodyParts>& PartTable() {
  static const std::array<PartInfo, kNumBodyParts> kTable = {{
      {BodyPart::kTorso, "torso", "", "", BodyPart::kBackground},
      {BodyPart::kLeftUpperArm, "left_upper_arm", "left_shoulder", "left_elbow", BodyPart::kTorso},
      {BodyPart::kLeftLowerArm, "left_lower_arm", "left_elbow", "left_wrist",
       BodyPart::kLeftUpperArm},
      {BodyPart::kRightUpperArm, "right_upper_arm", "right_shoulder", "right_elbow",
       BodyPart::kTorso},
      {BodyPart::kRightLowerArm, "right_lower_arm", "right_elbow", "right_wrist",
       BodyPart::kRightUpperArm},
      {BodyPart::kLeftThigh, "left_thigh", "left_hip", "left_knee", BodyPart::kTorso},
      {BodyPart::kLeftShin, "left_shin", "left_knee", "left_ankle", BodyPart::kLeftThigh},
      {BodyPart::kRightThigh, "right_thigh", "right_hip", "right_knee", BodyPart::kTorso},
      {BodyPart::kRightShin, "right_shin", "right_knee", "right_ankle", BodyPart::kRightThigh},
  }};
  return kTable;
}

const PartInfo& GetPartInfo(BodyPart part) {
  const int id = static_cast<int>(part);
  assert(id >= 1 && id <= kNumBodyParts && "GetPartInfo needs a body part, not background");
  return PartTable()[std::clamp(id, 1, kNumBodyParts) - 1];
}

std::string_view PartName(BodyPart part) {
  const int id = static_cast<int>(part);
  if (id < 1 || id > kNumBodyParts) return "background";
  return PartTable()[id - 1].name;
}

const std::array<TrackerJointInfo, 8>& TrackerJointTable() {
  static const std::array<TrackerJointInfo, 8> kTable = {{
      {"left_shoulder", BodyPart::kLeftUpperArm, 3},
      {"left_elbow", BodyPart::kLeftLowerArm, 1},
      {"right_shoulder", BodyPart::kRightUpperArm, 3},
      {"right_elbow", BodyPart::kRightLowerArm, 1},
      {"left_hip", BodyPart::kLeftThigh, 3},
      {"left_knee", BodyPart::kLeftShin, 1},
      {"right_hip", BodyPart::kRightThigh, 3},
      {"right_knee", BodyPart::kRightShin, 1},
  }};
  return kTable;
}

namespace {
constexpr std::string_view kTrunkSegmentPrefix = "torso_";
}  // namespace

std::string TrunkSegmentPartName(std::string_view role) {
  return std::string(kTrunkSegmentPrefix) + std::string(role);
}

std::string TrunkSegmentRole(std::string_view part_name) {
  if (part_name.size() <= kTrunkSegmentPrefix.size() ||
      part_name.substr(0, kTrunkSegmentPrefix.size()) != kTrunkSegmentPrefix) {
    return "";
  }
  return std::string(part_name.substr(kTrunkSegmentPrefix.size()));
}

std::vector<BodyPart> JointParts(const Skeleton& skeleton) {
  std::vector<BodyPart> parts(skeleton.num_joints(), BodyPart::kTorso);
  for (int i = 0; i < skeleton.num_joints(); ++i) {
    const Joint& joint = skeleton.joint(i);
    BodyPart part = BodyPart::kTorso;
    bool starts_part = false;
    if (!joint.role.empty()) {
      for (const PartInfo& info : PartTable()) {
        if (joint.role == info.root_role) {
          part = info.part;
          starts_part = true;
          break;
        }
      }
    }
    // Parents-first order: the parent's part is already known.
    if (!starts_part && joint.parent >= 0 && joint.parent < i) part = parts[joint.parent];
    parts[i] = part;
  }
  return parts;
}

}  // namespace sfsat
