// PointKdTree: exact nearest-neighbour queries on a static 3D point set.
//
// A balanced k-d tree (median split on the widest axis, small leaves) built
// once; Nearest() descends to the query's leaf and backtracks only into cells
// closer than the best distance so far, so the answer is exact. Queries are
// const and thread-safe. The tree owns a copy of the points. Units: those of
// the points (metres in sfsat).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

struct PointNeighbor {
  int index = -1;  // into the points given to Build
  double distance_m = 0.0;
};

class PointKdTree {
 public:
  // Fails on an empty set or a non-finite point (the message names its index).
  static StatusOr<PointKdTree> Build(const std::vector<Eigen::Vector3d>& points);

  PointNeighbor Nearest(const Eigen::Vector3d& q) const;
  PointNeighbor NearestBruteForce(const Eigen::Vector3d& q) const;  // the test oracle
  int size() const { return static_cast<int>(points_.size()); }

 private:
  struct Node {
    int first = 0;       // leaf: first slot; inner node: left child
    int count = 0;       // leaf: number of points (> 0); inner node: -(right child)
    int axis = 0;        // inner node: split axis
    double split = 0.0;  // inner node: left has coordinate <= split, right >= split
  };
  int BuildNode(int first, int count);

  std::vector<Node> nodes_;
  std::vector<Eigen::Vector3d> points_;  // in slot order
  std::vector<int> ids_;                 // original index of each slot
};

}  // namespace sfsat
