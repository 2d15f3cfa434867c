#include "metrics/shape/point_kd_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace sfsat {
namespace {
constexpr int kMaxLeafPoints = 8;
}  // namespace

StatusOr<PointKdTree> PointKdTree::Build(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return Status::Error("PointKdTree: the point set is empty");
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return Status::Error("PointKdTree: point " + std::to_string(i) + " is not finite");
    }
  }
  PointKdTree tree;
  tree.points_ = points;
  tree.ids_.resize(points.size());
  std::iota(tree.ids_.begin(), tree.ids_.end(), 0);
  tree.nodes_.reserve(2 * (points.size() / kMaxLeafPoints + 1));
  tree.BuildNode(0, static_cast<int>(points.size()));
  return tree;
}

int PointKdTree::BuildNode(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node());
  if (count <= kMaxLeafPoints) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  Eigen::Vector3d lo = points_[first];
  Eigen::Vector3d hi = points_[first];
  for (int i = first + 1; i < first + count; ++i) {
    lo = lo.cwiseMin(points_[i]);
    hi = hi.cwiseMax(points_[i]);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  // Sort points and ids together by a permutation of the slot range.
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), first);
  const int half = count / 2;
  std::nth_element(order.begin(), order.begin() + half, order.end(),
                   [&](int a, int b) { return points_[a][axis] < points_[b][axis]; });
  std::vector<Eigen::Vector3d> points(count);
  std::vector<int> ids(count);
  for (int i = 0; i < count; ++i) {
    points[i] = points_[order[i]];
    ids[i] = ids_[order[i]];
  }
  std::copy(points.begin(), points.end(), points_.begin() + first);
  std::copy(ids.begin(), ids.end(), ids_.begin() + first);
  nodes_[index].axis = axis;
  nodes_[index].split = points_[first + half][axis];
  const int left = BuildNode(first, half);
  const int right = BuildNode(first + half, count - half);
  nodes_[index].first = left;
  nodes_[index].count = -right;
  return index;
}

PointNeighbor PointKdTree::Nearest(const Eigen::Vector3d& q) const {
  double best_d2 = std::numeric_limits<double>::infinity();
  int best_slot = -1;
  // (node, lower bound on the squared distance to its cell along the split axes)
  std::pair<int, double> stack[256];
  int top = 0;
  stack[top++] = {0, 0.0};
  while (top > 0) {
    const auto [index, bound_d2] = stack[--top];
    if (bound_d2 >= best_d2) continue;
    const Node& node = nodes_[index];
    if (node.count > 0) {
      for (int slot = node.first; slot < node.first + node.count; ++slot) {
        const double d2 = (points_[slot] - q).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best_slot = slot;
        }
      }
      continue;
    }
    const double delta = q[node.axis] - node.split;
    const int near_child = delta <= 0.0 ? node.first : -node.count;
    const int far_child = delta <= 0.0 ? -node.count : node.first;
    // The far cell lies beyond the split plane; its distance is at least |delta|
    // (and at least the parent's bound).
    const double far_d2 = std::max(bound_d2, delta * delta);
    if (far_d2 < best_d2) stack[top++] = {far_child, far_d2};
    stack[top++] = {near_child, bound_d2};
  }
  return {ids_[best_slot], std::sqrt(best_d2)};
}

PointNeighbor PointKdTree::NearestBruteForce(const Eigen::Vector3d& q) const {
  double best_d2 = std::numeric_limits<double>::infinity();
  int best_slot = 0;
  for (int slot = 0; slot < size(); ++slot) {
    const double d2 = (points_[slot] - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_slot = slot;
    }
  }
  return {ids_[best_slot], std::sqrt(best_d2)};
}

}  // namespace sfsat
