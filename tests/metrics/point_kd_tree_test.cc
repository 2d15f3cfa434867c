#include "metrics/shape/point_kd_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace sfsat {
namespace {

TEST(PointKdTreeTest, MatchesBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {1, 2, 9, 100, 5000}) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < n; ++i) {
      // Clustered and duplicated points stress the median splits.
      Eigen::Vector3d p(u(rng), u(rng), 0.01 * u(rng));
      if (i % 7 == 0 && !points.empty()) p = points[i / 2];
      points.push_back(p);
    }
    StatusOr<PointKdTree> tree = PointKdTree::Build(points);
    ASSERT_TRUE(tree.ok()) << tree.message();
    for (int q = 0; q < 500; ++q) {
      const Eigen::Vector3d query(1.3 * u(rng), 1.3 * u(rng), 0.3 * u(rng));
      const PointNeighbor fast = tree->Nearest(query);
      const PointNeighbor slow = tree->NearestBruteForce(query);
      ASSERT_DOUBLE_EQ(fast.distance_m, slow.distance_m) << "n " << n << " query " << q;
      EXPECT_DOUBLE_EQ((points[fast.index] - query).norm(), fast.distance_m);
    }
  }
}

TEST(PointKdTreeTest, RejectsEmptyAndNonFinite) {
  StatusOr<PointKdTree> tree = PointKdTree::Build({});
  ASSERT_FALSE(tree.ok());
  EXPECT_EQ(tree.message(), "PointKdTree: the point set is empty");
  tree = PointKdTree::Build({{0, 0, 0}, {0, std::numeric_limits<double>::quiet_NaN(), 0}});
  ASSERT_FALSE(tree.ok());
  EXPECT_EQ(tree.message(), "PointKdTree: point 1 is not finite");
}

}  // namespace
}  // namespace sfsat
