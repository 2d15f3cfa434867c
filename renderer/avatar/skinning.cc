#include "renderer/avatar/skinning.h"

#include <cstdio>
#include <cstdlib>

namespace sfsat {

std::vector<Eigen::Matrix4f> SkinMatrices(const Skeleton& skeleton, const SkeletonPose& pose) {
  const std::vector<Rigid3d> posed = skeleton.WorldFromJoint(pose);
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();
  std::vector<Eigen::Matrix4f> skin(posed.size());
  for (size_t j = 0; j < posed.size(); ++j) {
    // Composed in double, then rounded once.
    skin[j] = (posed[j] * rest[j].Inverse()).ToMatrix().cast<float>();
  }
  return skin;
}

void SkinMesh(const AvatarMesh& mesh, const std::vector<Eigen::Matrix4f>& skin_matrices,
              std::vector<Eigen::Vector3f>* positions, std::vector<Eigen::Vector3f>* normals) {
  const size_t n = mesh.positions.size();
  if (mesh.joints.size() != n || mesh.weights.size() != n || mesh.normals.size() != n) {
    std::fprintf(stderr, "SkinMesh: mesh joints/weights/normals must have %zu entries\n", n);
    std::abort();
  }
  positions->resize(n);
  normals->resize(n);
  const size_t num_joints = skin_matrices.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& joints = mesh.joints[i];
    const auto& weights = mesh.weights[i];
    Eigen::Matrix<float, 3, 4> blended = Eigen::Matrix<float, 3, 4>::Zero();
    float sum = 0.0f;
    for (int k = 0; k < kMaxInfluences; ++k) {
      const float w = weights[k];
      if (w == 0.0f) continue;
      if (joints[k] >= num_joints) {
        std::fprintf(stderr, "SkinMesh: vertex %zu uses joint %d of %zu\n", i, joints[k],
                     num_joints);
        std::abort();
      }
      blended.noalias() += w * skin_matrices[joints[k]].topRows<3>();
      sum += w;
    }
    if (!(sum > 0.0f)) {
      (*positions)[i] = mesh.positions[i];
      (*normals)[i] = mesh.normals[i];
      continue;
    }
    blended /= sum;
    (*positions)[i] = blended.leftCols<3>() * mesh.positions[i] + blended.col(3);
    const Eigen::Vector3f normal = blended.leftCols<3>() * mesh.normals[i];
    const float length = normal.norm();
    (*normals)[i] = length > 0.0f ? Eigen::Vector3f(normal / length) : mesh.normals[i];
  }
}

}  // namespace sfsat
