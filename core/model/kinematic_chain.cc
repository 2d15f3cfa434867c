#include "core/model/kinematic_chain.h"

#include <algorithm>

namespace sfsat {

StatusOr<KinematicChain> KinematicChain::FromModel(const ArticulatedModel& model) {
  ArticulatedModel structure;
  structure.parts = model.parts;
  structure.joints = model.joints;
  structure.torso_pivot_in_reference_m = model.torso_pivot_in_reference_m;
  const Status status = structure.Validate();
  if (!status.ok()) return status.WithContext("KinematicChain::FromModel");

  KinematicChain chain;
  chain.blocks_ = model.DofLayout();
  chain.num_dof_ = model.NumDof();
  Block torso;
  torso.is_torso = true;
  torso.pivot = model.torso_pivot_in_reference_m;
  chain.block_geometry_.push_back(torso);
  for (const ModelJoint& joint : model.joints) {
    Block block;
    block.is_hinge = joint.type == JointType::kHinge;
    block.pivot = joint.position_in_reference_m;
    block.axis = joint.hinge_axis_in_reference.normalized();
    chain.block_geometry_.push_back(block);
  }
  for (size_t p = 0; p < model.parts.size(); ++p) {
    Part part;
    part.id = model.parts[p].id;
    part.parent = p == 0 ? -1 : model.FindPart(model.parts[p].parent_id);
    part.block = p == 0 ? 0 : model.FindJointOfPart(part.id) + 1;
    if (part.parent >= 0) part.block_path = chain.parts_[part.parent].block_path;
    part.block_path.push_back(part.block);
    chain.parts_.push_back(part);
  }
  // Trunk parts: children-first, a part is trunk when it branches or a child is trunk.
  const int num_parts = static_cast<int>(chain.parts_.size());
  std::vector<int> num_children(num_parts, 0);
  std::vector<bool> trunk(num_parts, false);
  for (int p = num_parts - 1; p >= 0; --p) {
    const int parent = chain.parts_[p].parent;
    trunk[p] = trunk[p] || p == 0 || num_children[p] >= 2;
    if (parent < 0) continue;
    ++num_children[parent];
    if (trunk[p]) trunk[parent] = true;
  }
  // Parents-first: a limb part's limb root is its own when its parent is trunk.
  for (int p = 0; p < num_parts; ++p) {
    Part& part = chain.parts_[p];
    if (trunk[p]) continue;
    const Part& parent = chain.parts_[part.parent];
    part.limb_root = trunk[part.parent] ? p : parent.limb_root;
  }
  return chain;
}

KinematicChain KinematicChain::RigidBody(const Eigen::Vector3d& pivot_in_reference_m) {
  KinematicChain chain;
  chain.blocks_ = {DofBlock{"torso", 0, 6}};
  chain.num_dof_ = 6;
  Block torso;
  torso.is_torso = true;
  torso.pivot = pivot_in_reference_m;
  chain.block_geometry_.push_back(torso);
  Part part;
  part.id = 1;
  part.block_path = {0};
  chain.parts_.push_back(part);
  return chain;
}

int KinematicChain::PartIndex(int part_id) const {
  for (size_t i = 0; i < parts_.size(); ++i) {
    if (parts_[i].id == part_id) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::vector<int>> KinematicChain::HierarchicalBlockGroups() const {
  std::vector<int> trunk;
  for (const Part& part : parts_) {
    if (part.limb_root < 0) trunk.push_back(part.block);
  }
  std::sort(trunk.begin(), trunk.end());
  std::vector<std::vector<int>> groups = {trunk};
  for (size_t p = 0; p < parts_.size(); ++p) {
    if (parts_[p].limb_root != static_cast<int>(p)) continue;
    std::vector<int> group;
    for (const Part& part : parts_) {
      if (part.limb_root == static_cast<int>(p)) group.push_back(part.block);
    }
    std::sort(group.begin(), group.end());
    groups.push_back(group);
  }
  return groups;
}

RigidArray<double> RigidArrayFromRigid3d(const Rigid3d& rigid) {
  RigidArray<double> out;
  QuaternionToArray(rigid.rotation, out.q);
  for (int i = 0; i < 3; ++i) out.t[i] = rigid.translation[i];
  return out;
}

Rigid3d Rigid3dFromRigidArray(const RigidArray<double>& rigid) {
  return Rigid3d(ArrayToQuaternion(rigid.q).normalized(),
                 Eigen::Vector3d(rigid.t[0], rigid.t[1], rigid.t[2]));
}

std::vector<Rigid3d> PartTransformsRigid3d(const KinematicChain& chain,
                                           const std::vector<double>& state) {
  CHECK_EQ(static_cast<int>(state.size()), chain.num_dof());
  std::vector<RigidArray<double>> transforms(chain.num_parts());
  chain.PartTransforms(state.data(), transforms.data());
  std::vector<Rigid3d> out;
  out.reserve(transforms.size());
  for (const auto& t : transforms) out.push_back(Rigid3dFromRigidArray(t));
  return out;
}

}  // namespace sfsat
