// Kinematics of the articulated model: Cheung et al. Part II eqs. (1)-(3),
// generalised from one joint to the part tree, for double and ceres::Jet.
//
// State vector (core/model/articulated_model.h, "DOF layout"): block 0 is the root
// part (torso): angle-axis a (3, radians, reference world axes) and translation t
// (3, metres); block j + 1 is joints[j]: angle-axis (3) for a ball joint, or the
// angle theta (1, radians, right-handed about the hinge axis) for a hinge.
//
// Each part p gets a rigid transform M_p that maps its points X, given in the
// reference frame (world coordinates at the reference pose), to the current world:
//   M_root(X) = R(a) (X - c) + c + t                 c: torso pivot
//   M_b(X)    = M_a( Y + R_b (X - Y) )               a: parent of b, Y: joint of b
// with R_b = R(aa_b) or R(theta_b * axis_b) in reference axes (the paper's Q_b).
// So R(M_b) = R(M_a) R_b, and R_b = R(M_a)^-1 R(M_b) is exactly the ground-truth
// joint angle of core/ground_truth/ground_truth.h (Q_b = R(D_a)^-1 R(D_b)); the zero
// state is the reference pose (every M_p = identity).
//
// Transforms are core/skeleton/forward_kinematics.h RigidArrays (quaternion
// [w, x, y, z] + translation) composed with its templated helpers.
#pragma once

#include <glog/logging.h>

#include <Eigen/Core>
#include <vector>

#include "core/model/articulated_model.h"
#include "core/skeleton/forward_kinematics.h"
#include "core/util/status.h"

namespace sfsat {

class KinematicChain {
 public:
  KinematicChain() = default;
  // Copies the model's tree; fails when the model's structure does not validate.
  static StatusOr<KinematicChain> FromModel(const ArticulatedModel& model);
  // A rigid body: one part (id 1) moved by the torso block alone,
  // M(X) = R(a) (X - c) + c + t with pivot c.
  static KinematicChain RigidBody(const Eigen::Vector3d& pivot_in_reference_m);

  int num_parts() const { return static_cast<int>(parts_.size()); }
  int num_blocks() const { return static_cast<int>(blocks_.size()); }
  int num_dof() const { return num_dof_; }
  // Block 0: the torso; block j + 1: joint j. Offsets and sizes in the state vector.
  const std::vector<DofBlock>& layout() const { return blocks_; }
  // Part index (order of model.parts) of a part id, or -1.
  int PartIndex(int part_id) const;
  int part_id(int part) const { return parts_[part].id; }
  int parent(int part) const { return parts_[part].parent; }  // -1 for the root
  // Blocks that move the part, root first: {0, ..., block of the part's joint}.
  const std::vector<int>& BlockPath(int part) const { return parts_[part].block_path; }
  // The trunk: the root and every part whose subtree branches (a part with two or
  // more child parts, or an ancestor of one). The paper's model has only the torso;
  // with trunk segments (core/model/articulated_model.h TrunkSegmentBodyModelStructure)
  // it holds the torso and every segment up to the one that carries both arms. Everything else is a
  // limb: a chain hanging off the trunk.
  bool IsTrunk(int part) const { return parts_[part].limb_root < 0; }
  // The first part of the limb holding `part` (its ancestor-or-self whose parent is
  // in the trunk); -1 for a trunk part.
  int LimbRoot(int part) const { return parts_[part].limb_root; }
  // Block groups of hierarchical tracking (Part II §3.3): the trunk's blocks (for
  // the paper's model {0}, the torso), then for each limb, in part order, the
  // blocks of its parts (shoulder + elbow), ascending.
  std::vector<std::vector<int>> HierarchicalBlockGroups() const;

  // The motion contributed by one block, as a rigid transform in reference
  // coordinates: for the torso T(c + t) R(a) T(-c), for a joint T(Y) R_b T(-Y).
  template <typename T>
  RigidArray<T> BlockTransform(int block, const T* values) const;

  // M_p of one part from the values of the blocks on its path (path_values[i]
  // points at the values of block BlockPath(part)[i]). This is the shape of a
  // Ceres cost functor's parameter blocks.
  template <typename T>
  RigidArray<T> PartTransform(int part, const T* const* path_values) const;

  // M_p for every part from a full state vector of num_dof() values.
  template <typename T>
  void PartTransforms(const T* state, RigidArray<T>* world_from_reference_part) const;

 private:
  struct Block {
    bool is_torso = false;
    bool is_hinge = false;
    Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  // c or Y, reference frame
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // hinge only
  };
  struct Part {
    int id = 0;
    int parent = -1;
    int block = 0;  // block of the joint that moves it (0 for the root)
    std::vector<int> block_path;
    int limb_root = -1;  // LimbRoot()
  };
  std::vector<Part> parts_;
  std::vector<Block> block_geometry_;
  std::vector<DofBlock> blocks_;
  int num_dof_ = 0;
};

// Convenience: M_p of every part of a model (index = order of model.parts) from a
// full state. Builds a KinematicChain each call; CHECKs that the model is valid.
template <typename T>
void PartTransforms(const ArticulatedModel& model, const T* state,
                    RigidArray<T>* world_from_reference_part);

// Double helpers for callers outside the optimiser.
RigidArray<double> RigidArrayFromRigid3d(const Rigid3d& rigid);
Rigid3d Rigid3dFromRigidArray(const RigidArray<double>& rigid);
// All part transforms as Rigid3d (index = part index).
std::vector<Rigid3d> PartTransformsRigid3d(const KinematicChain& chain,
                                           const std::vector<double>& state);

// ---------------------------------------------------------------------------
// Implementation.

template <typename T>
RigidArray<T> KinematicChain::BlockTransform(int block, const T* values) const {
  const Block& g = block_geometry_[block];
  RigidArray<double> minus_pivot;
  minus_pivot.q[0] = 1.0;
  minus_pivot.q[1] = minus_pivot.q[2] = minus_pivot.q[3] = 0.0;
  for (int i = 0; i < 3; ++i) minus_pivot.t[i] = -g.pivot[i];
  if (g.is_torso) {
    const T shifted[3] = {values[3] + T(g.pivot[0]), values[4] + T(g.pivot[1]),
                          values[5] + T(g.pivot[2])};
    return ComposeRigid(RigidFromAngleAxis(values, shifted), CastRigid<T>(minus_pivot));
  }
  RigidArray<double> plus_pivot = minus_pivot;
  for (int i = 0; i < 3; ++i) plus_pivot.t[i] = g.pivot[i];
  if (g.is_hinge) {
    const T aa[3] = {values[0] * T(g.axis[0]), values[0] * T(g.axis[1]), values[0] * T(g.axis[2])};
    return ComposeRigid(ChainLink(plus_pivot, aa), CastRigid<T>(minus_pivot));
  }
  return ComposeRigid(ChainLink(plus_pivot, values), CastRigid<T>(minus_pivot));
}

template <typename T>
RigidArray<T> KinematicChain::PartTransform(int part, const T* const* path_values) const {
  const std::vector<int>& path = parts_[part].block_path;
  RigidArray<T> m = BlockTransform(path[0], path_values[0]);
  for (size_t i = 1; i < path.size(); ++i) {
    m = ComposeRigid(m, BlockTransform(path[i], path_values[i]));
  }
  return m;
}

template <typename T>
void KinematicChain::PartTransforms(const T* state,
                                    RigidArray<T>* world_from_reference_part) const {
  // Parents-first order: each part composes its parent's finished transform.
  for (size_t p = 0; p < parts_.size(); ++p) {
    const Part& part = parts_[p];
    const RigidArray<T> local = BlockTransform(part.block, state + blocks_[part.block].offset);
    world_from_reference_part[p] =
        part.parent < 0 ? local : ComposeRigid(world_from_reference_part[part.parent], local);
  }
}

template <typename T>
void PartTransforms(const ArticulatedModel& model, const T* state,
                    RigidArray<T>* world_from_reference_part) {
  StatusOr<KinematicChain> chain = KinematicChain::FromModel(model);
  CHECK(chain.ok()) << chain.message();
  chain->PartTransforms(state, world_from_reference_part);
}

}  // namespace sfsat
