// Linear blend skinning (LBS) on the CPU.
//
// Conventions (renderer/avatar/avatar.h):
//  - The rest pose is the bind pose: mesh.positions/normals are rest-pose world
//    coordinates (Z up, metres).
//  - Skin matrix of joint j: world_from_joint(pose)[j] * world_from_joint(rest)[j]^-1,
//    a 4x4 rigid transform in world coordinates.
//  - A vertex moves by the weighted sum of its influences' skin matrices. Weights
//    are renormalized by their sum, so sums that drift from 1 (e.g. quantized
//    glTF weights) are handled; a vertex whose weights sum to <= 0 keeps its
//    rest position and normal.
//  - Normals are transformed by the blended 3x3 block and renormalized (exact for
//    rigidly moving regions; the usual LBS approximation where joints blend).
//
// Performance: single-threaded. At the avatar's ~10k vertices skinning takes
// ~0.1 ms, well below one render, so threads would cost more (start-up) than
// they save; see benchmarks/render_benchmark.cc (BM_SkinMesh).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/skeleton/skeleton.h"
#include "renderer/avatar/avatar.h"

namespace sfsat {

// One matrix per skeleton joint; pose.local_rotations must have one entry per joint.
std::vector<Eigen::Matrix4f> SkinMatrices(const Skeleton& skeleton, const SkeletonPose& pose);

// Posed positions and normals (world) of every mesh vertex. Resizes the outputs
// (no allocation when they already have the right size). Joint indices must be
// < skin_matrices.size() (CHECKed).
void SkinMesh(const AvatarMesh& mesh, const std::vector<Eigen::Matrix4f>& skin_matrices,
              std::vector<Eigen::Vector3f>* positions, std::vector<Eigen::Vector3f>* normals);

}  // namespace sfsat
