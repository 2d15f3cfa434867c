#include "metrics/track/similarity_alignment.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

namespace sfsat {

std::optional<SimilarityTransform> AlignSimilarity(const std::vector<Eigen::Vector3d>& from,
                                                   const std::vector<Eigen::Vector3d>& to) {
  const int n = static_cast<int>(from.size());
  if (n < 3 || to.size() != from.size()) return std::nullopt;
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    src.col(i) = from[i];
    dst.col(i) = to[i];
  }
  // Degenerate source: the centred points span less than a plane.
  const Eigen::Matrix3Xd centred = src.colwise() - src.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
  const Eigen::Vector3d sigma = svd.singularValues();
  if (!(sigma[0] > 0) || sigma[1] <= 1e-9 * sigma[0]) return std::nullopt;
  const Eigen::Matrix4d m = Eigen::umeyama(src, dst, true);
  SimilarityTransform out;
  const Eigen::Matrix3d sr = m.topLeftCorner<3, 3>();
  out.scale = std::cbrt(sr.determinant());
  out.rotation = sr / out.scale;
  out.translation = m.topRightCorner<3, 1>();
  if (!std::isfinite(out.scale) || out.scale <= 0) return std::nullopt;
  return out;
}

}  // namespace sfsat
