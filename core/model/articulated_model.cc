#include "core/model/articulated_model.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "core/skeleton/body_model.h"

namespace sfsat {
namespace {

bool IsFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string Field(const char* array, size_t index, const char* member) {
  return std::string(array) + "[" + std::to_string(index) + "]." + member;
}

// The DOFs on each part's chain from the root (the torso's 6 and every joint's on
// the way), at most kMaxModelPathDof. The tree and the joints are valid already.
Status CheckPathDof(const ArticulatedModel& model) {
  std::vector<int> path_dof(model.parts.size(), 6);
  for (size_t i = 1; i < model.parts.size(); ++i) {
    const ModelPart& part = model.parts[i];
    const int parent = model.FindPart(part.parent_id);
    const int joint = model.FindJointOfPart(part.id);
    path_dof[i] = path_dof[parent] + model.joints[joint].dof();
    if (path_dof[i] > kMaxModelPathDof) {
      return Status::Error(Field("parts", i, "parent") +
                           ": the kinematic chain from the root to part '" + part.name + "' has " +
                           std::to_string(path_dof[i]) +
                           " DOFs (6 for the torso and those of the joints on the way), more "
                           "than the tracker's limit of " +
                           std::to_string(kMaxModelPathDof));
    }
  }
  return Status::Ok();
}

}  // namespace

const char* JointTypeName(JointType type) { return type == JointType::kBall ? "ball" : "hinge"; }

int ArticulatedModel::FindPart(int part_id) const {
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].id == part_id) return static_cast<int>(i);
  }
  return -1;
}

int ArticulatedModel::FindJoint(const std::string& role) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].role == role) return static_cast<int>(i);
  }
  return -1;
}

int ArticulatedModel::FindJointOfPart(int child_part_id) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].child_part_id == child_part_id) return static_cast<int>(i);
  }
  return -1;
}

std::vector<DofBlock> ArticulatedModel::DofLayout() const {
  std::vector<DofBlock> layout;
  layout.push_back({parts.empty() ? std::string("torso") : parts[0].name, 0, 6});
  int offset = 6;
  for (const ModelJoint& joint : joints) {
    layout.push_back({joint.role, offset, joint.dof()});
    offset += joint.dof();
  }
  return layout;
}

int ArticulatedModel::NumDof() const {
  int n = 6;
  for (const ModelJoint& joint : joints) n += joint.dof();
  return n;
}

Status ArticulatedModel::Validate() const {
  if (parts.empty()) return Status::Error("parts: expected at least one part (the torso)");
  std::set<int> seen_ids;
  std::set<std::string> seen_names;
  for (size_t i = 0; i < parts.size(); ++i) {
    const ModelPart& part = parts[i];
    if (part.id <= 0) {
      return Status::Error(Field("parts", i, "id") + ": expected a positive integer, got " +
                           std::to_string(part.id));
    }
    if (!seen_ids.insert(part.id).second) {
      return Status::Error(Field("parts", i, "id") + ": duplicate part id " +
                           std::to_string(part.id));
    }
    if (part.name.empty()) return Status::Error(Field("parts", i, "name") + ": expected a name");
    if (!seen_names.insert(part.name).second) {
      return Status::Error(Field("parts", i, "name") + ": duplicate part name '" + part.name + "'");
    }
    if (i == 0) {
      if (part.parent_id != 0) {
        return Status::Error(Field("parts", i, "parent") +
                             ": the first part is the root and must have parent 0");
      }
    } else {
      if (part.parent_id == 0) {
        return Status::Error(Field("parts", i, "parent") +
                             ": only the first part may be a root (parent 0)");
      }
      // Parents-first: the parent must already have been seen.
      if (seen_ids.count(part.parent_id) == 0 || part.parent_id == part.id) {
        return Status::Error(Field("parts", i, "parent") + ": part id " +
                             std::to_string(part.parent_id) +
                             " is not an earlier part (parts must be listed parents-first)");
      }
    }
  }
  if (joints.size() + 1 != parts.size()) {
    return Status::Error("joints: expected one joint per non-root part (" +
                         std::to_string(parts.size() - 1) + "), got " +
                         std::to_string(joints.size()));
  }
  std::set<int> jointed_parts;
  std::set<std::string> roles;
  for (size_t i = 0; i < joints.size(); ++i) {
    const ModelJoint& joint = joints[i];
    if (joint.role.empty()) return Status::Error(Field("joints", i, "role") + ": expected a name");
    if (!roles.insert(joint.role).second) {
      return Status::Error(Field("joints", i, "role") + ": duplicate role '" + joint.role + "'");
    }
    const int part_index = FindPart(joint.child_part_id);
    if (part_index <= 0) {
      return Status::Error(Field("joints", i, "child_part") + ": " +
                           std::to_string(joint.child_part_id) +
                           " is not the id of a non-root part");
    }
    if (!jointed_parts.insert(joint.child_part_id).second) {
      return Status::Error(Field("joints", i, "child_part") + ": part " +
                           std::to_string(joint.child_part_id) + " already has a joint");
    }
    if (!IsFinite(joint.position_in_reference_m)) {
      return Status::Error(Field("joints", i, "position_m") + ": expected finite values");
    }
    if (joint.type == JointType::kHinge) {
      const double norm = joint.hinge_axis_in_reference.norm();
      if (!IsFinite(joint.hinge_axis_in_reference) || std::abs(norm - 1.0) > 1e-6) {
        return Status::Error(Field("joints", i, "hinge_axis") + ": expected a unit vector");
      }
    }
  }
  SFSAT_RETURN_IF_ERROR(CheckPathDof(*this));
  if (!IsFinite(torso_pivot_in_reference_m)) {
    return Status::Error("torso_pivot_m: expected finite values");
  }
  for (size_t i = 0; i < end_sites.size(); ++i) {
    const ModelEndSite& site = end_sites[i];
    if (site.role.empty())
      return Status::Error(Field("end_sites", i, "role") + ": expected a name");
    if (!roles.insert(site.role).second) {
      return Status::Error(Field("end_sites", i, "role") + ": duplicate role '" + site.role +
                           "' (joints and end sites share one name space)");
    }
    if (FindPart(site.part_id) < 0) {
      return Status::Error(Field("end_sites", i, "part") + ": " + std::to_string(site.part_id) +
                           " is not a part id");
    }
    if (!IsFinite(site.position_in_reference_m)) {
      return Status::Error(Field("end_sites", i, "position_m") + ": expected finite values");
    }
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const ModelPoint& p = points[i];
    if (!IsFinite(p.position_in_reference_m)) {
      return Status::Error(Field("points", i, "position") + ": expected finite values");
    }
    if (!IsFinite(p.color_rgb) || p.color_rgb.minCoeff() < 0.0 || p.color_rgb.maxCoeff() > 1.0) {
      return Status::Error(Field("points", i, "color") + ": expected values in [0, 1]");
    }
    if (seen_ids.count(p.part_id) == 0) {
      return Status::Error(Field("points", i, "part") + ": " + std::to_string(p.part_id) +
                           " is not a part id");
    }
  }
  const size_t num_cameras = reference_cameras.cameras.size();
  if (reference_images.size() != num_cameras || reference_masks.size() != num_cameras) {
    return Status::Error(
        "reference images: expected one image and one mask per reference camera (" +
        std::to_string(num_cameras) + "), got " + std::to_string(reference_images.size()) +
        " images and " + std::to_string(reference_masks.size()) + " masks");
  }
  for (size_t i = 0; i < num_cameras; ++i) {
    const Camera& camera = reference_cameras.cameras[i];
    const cv::Size size(camera.intrinsics.width, camera.intrinsics.height);
    if (reference_images[i].type() != CV_8UC3 || reference_images[i].size() != size) {
      return Status::Error("reference image of camera '" + camera.name +
                           "': expected CV_8UC3 of the camera's size " +
                           std::to_string(size.width) + "x" + std::to_string(size.height));
    }
    if (reference_masks[i].type() != CV_8UC1 || reference_masks[i].size() != size) {
      return Status::Error("reference mask of camera '" + camera.name +
                           "': expected CV_8UC1 of the camera's size " +
                           std::to_string(size.width) + "x" + std::to_string(size.height));
    }
  }
  return Status::Ok();
}

ArticulatedModel DefaultBodyModelStructure() {
  ArticulatedModel model;
  for (const PartInfo& info : PartTable()) {
    model.parts.push_back({static_cast<int>(info.part), info.name, static_cast<int>(info.parent)});
  }
  for (const TrackerJointInfo& info : TrackerJointTable()) {
    ModelJoint joint;
    joint.role = info.role;
    joint.child_part_id = static_cast<int>(info.child);
    joint.type = info.dof == 3 ? JointType::kBall : JointType::kHinge;
    model.joints.push_back(joint);
  }
  return model;
}

ArticulatedModel TrunkSegmentBodyModelStructure(const std::vector<std::string>& trunk_roles) {
  const ArticulatedModel paper = DefaultBodyModelStructure();
  ArticulatedModel model;
  model.parts.push_back(paper.parts[0]);
  int parent_id = paper.parts[0].id;
  for (size_t k = 0; k < trunk_roles.size(); ++k) {
    const int id = kFirstTrunkSegmentPartId + static_cast<int>(k);
    model.parts.push_back({id, TrunkSegmentPartName(trunk_roles[k]), parent_id});
    ModelJoint joint;
    joint.role = trunk_roles[k];
    joint.child_part_id = id;
    joint.type = JointType::kBall;
    model.joints.push_back(joint);
    parent_id = id;
  }
  for (size_t p = 1; p < paper.parts.size(); ++p) {
    ModelPart part = paper.parts[p];
    const BodyPart body_part = static_cast<BodyPart>(part.id);
    const bool is_arm =
        body_part == BodyPart::kLeftUpperArm || body_part == BodyPart::kRightUpperArm;
    if (is_arm) part.parent_id = parent_id;
    model.parts.push_back(part);
  }
  for (const ModelJoint& joint : paper.joints) model.joints.push_back(joint);
  return model;
}

}  // namespace sfsat
