#include "metrics/shape/mesh_surface_distance.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "metrics/shape/closest_point_on_triangle.h"

namespace sfsat {
namespace {

constexpr int kMaxLeafTriangles = 4;

double SquaredDistanceToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& box_min,
                            const Eigen::Vector3d& box_max) {
  const Eigen::Vector3d below = (box_min - p).cwiseMax(0.0);
  const Eigen::Vector3d above = (p - box_max).cwiseMax(0.0);
  return (below + above).squaredNorm();
}

}  // namespace

StatusOr<MeshSurfaceDistance> MeshSurfaceDistance::Build(const TriangleMesh& mesh) {
  SFSAT_RETURN_IF_ERROR(mesh.Check().WithContext("MeshSurfaceDistance"));
  MeshSurfaceDistance result;
  const int num = static_cast<int>(mesh.triangles.size());
  result.triangle_ids_.resize(num);
  std::iota(result.triangle_ids_.begin(), result.triangle_ids_.end(), 0);
  std::vector<Eigen::Vector3d> centroids(num);
  result.corners_.resize(3 * static_cast<size_t>(num));
  for (int t = 0; t < num; ++t) {
    const auto corners = mesh.Corners(t);
    centroids[t] = (corners[0] + corners[1] + corners[2]) / 3.0;
    for (int k = 0; k < 3; ++k) result.corners_[3 * t + k] = corners[k];
  }
  result.nodes_.reserve(2 * static_cast<size_t>(num / kMaxLeafTriangles + 1));
  result.BuildNode(0, num, centroids);
  // Put the corners in leaf order, so a leaf reads contiguous memory.
  std::vector<Eigen::Vector3d> ordered(result.corners_.size());
  for (int slot = 0; slot < num; ++slot) {
    const int t = result.triangle_ids_[slot];
    for (int k = 0; k < 3; ++k) ordered[3 * slot + k] = result.corners_[3 * t + k];
  }
  result.corners_ = std::move(ordered);
  return result;
}

// Median split along the longest axis of the centroids' bounds. Returns the
// node index. corners_ is still indexed by original triangle here.
int MeshSurfaceDistance::BuildNode(int first, int count, std::vector<Eigen::Vector3d>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node());
  Eigen::Vector3d box_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d box_max = -box_min;
  Eigen::Vector3d centroid_min = box_min;
  Eigen::Vector3d centroid_max = box_max;
  for (int slot = first; slot < first + count; ++slot) {
    const int t = triangle_ids_[slot];
    for (int k = 0; k < 3; ++k) {
      box_min = box_min.cwiseMin(corners_[3 * t + k]);
      box_max = box_max.cwiseMax(corners_[3 * t + k]);
    }
    centroid_min = centroid_min.cwiseMin(centroids[t]);
    centroid_max = centroid_max.cwiseMax(centroids[t]);
  }
  nodes_[index].box_min = box_min;
  nodes_[index].box_max = box_max;
  if (count <= kMaxLeafTriangles) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (centroid_max - centroid_min).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(triangle_ids_.begin() + first, triangle_ids_.begin() + first + half,
                   triangle_ids_.begin() + first + count,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  const int left = BuildNode(first, half, centroids);
  const int right = BuildNode(first + half, count - half, centroids);
  nodes_[index].first = left;
  nodes_[index].count = -right;  // inner node: negative count holds the right child
  return index;
}

SurfaceHit MeshSurfaceDistance::Closest(const Eigen::Vector3d& p) const {
  SurfaceHit best;
  double best_d2 = std::numeric_limits<double>::infinity();
  // Explicit stack of (node, squared distance to its box).
  std::pair<int, double> stack[128];
  int top = 0;
  stack[top++] = {0, SquaredDistanceToBox(p, nodes_[0].box_min, nodes_[0].box_max)};
  while (top > 0) {
    const auto [index, box_d2] = stack[--top];
    if (box_d2 >= best_d2) continue;
    const Node& node = nodes_[index];
    if (node.count > 0) {
      for (int slot = node.first; slot < node.first + node.count; ++slot) {
        const TrianglePoint q = ClosestPointOnTriangle(
            p, corners_[3 * slot], corners_[3 * slot + 1], corners_[3 * slot + 2]);
        const double d2 = (q.point - p).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best.point_m = q.point;
          best.barycentric = q.barycentric;
          best.triangle = triangle_ids_[slot];
        }
      }
      continue;
    }
    const int left = node.first;
    const int right = -node.count;
    const double d_left = SquaredDistanceToBox(p, nodes_[left].box_min, nodes_[left].box_max);
    const double d_right = SquaredDistanceToBox(p, nodes_[right].box_min, nodes_[right].box_max);
    // Push the farther child first so the nearer one is searched first.
    if (d_left < d_right) {
      if (d_right < best_d2) stack[top++] = {right, d_right};
      if (d_left < best_d2) stack[top++] = {left, d_left};
    } else {
      if (d_left < best_d2) stack[top++] = {left, d_left};
      if (d_right < best_d2) stack[top++] = {right, d_right};
    }
  }
  best.distance_m = std::sqrt(best_d2);
  return best;
}

SurfaceHit MeshSurfaceDistance::ClosestBruteForce(const Eigen::Vector3d& p) const {
  SurfaceHit best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int slot = 0; slot < num_triangles(); ++slot) {
    const TrianglePoint q = ClosestPointOnTriangle(p, corners_[3 * slot], corners_[3 * slot + 1],
                                                   corners_[3 * slot + 2]);
    const double d2 = (q.point - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best.point_m = q.point;
      best.barycentric = q.barycentric;
      best.triangle = triangle_ids_[slot];
    }
  }
  best.distance_m = std::sqrt(best_d2);
  return best;
}

}  // namespace sfsat
