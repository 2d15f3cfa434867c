// Similarity (Procrustes) alignment of point sets, for PA-MPJPE.
//
// Finds s, R, t minimising sum_i |s R x_i + t - y_i|^2 in closed form (Umeyama,
// "Least-squares estimation of transformation parameters between two point
// patterns", PAMI 1991; Eigen::umeyama), with R a proper rotation (det +1).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace sfsat {

struct SimilarityTransform {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const {
    return scale * (rotation * x) + translation;
  }
};

// The similarity that maps `from` onto `to` best in least squares. Empty when the
// sets differ in size, have fewer than 3 points, or `from` is degenerate (all points
// on a line: the rotation is then not determined).
std::optional<SimilarityTransform> AlignSimilarity(const std::vector<Eigen::Vector3d>& from,
                                                   const std::vector<Eigen::Vector3d>& to);

}  // namespace sfsat
