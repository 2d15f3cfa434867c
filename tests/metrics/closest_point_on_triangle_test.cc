#include "metrics/shape/closest_point_on_triangle.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace sfsat {
namespace {

// Minimum distance from p to a dense barycentric grid of the triangle, and
// the grid's resolution (the farthest any triangle point is from a grid node).
double DenseSampleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b, const Eigen::Vector3d& c, int n,
                           double* resolution) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; i + j <= n; ++j) {
      const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
      const Eigen::Vector3d q = a + u * (b - a) + v * (c - a);
      best = std::min(best, (p - q).norm());
    }
  }
  *resolution = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) / n;
  return best;
}

TEST(ClosestPointOnTriangleTest, MatchesDenseSamplingOnRandomTriangles) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)),
        c(u(rng), u(rng), u(rng));
    const Eigen::Vector3d p = 1.5 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const TrianglePoint q = ClosestPointOnTriangle(p, a, b, c);
    // The answer is a point of the triangle ...
    EXPECT_GE(q.barycentric.minCoeff(), -1e-12);
    EXPECT_NEAR(q.barycentric.sum(), 1.0, 1e-12);
    EXPECT_LT(
        (q.point - (q.barycentric[0] * a + q.barycentric[1] * b + q.barycentric[2] * c)).norm(),
        1e-12);
    // ... at most as far as any sample of it, and no farther than the nearest
    // sample minus the sampling resolution.
    double resolution = 0.0;
    const double sampled = DenseSampleDistance(p, a, b, c, 150, &resolution);
    const double exact = (p - q.point).norm();
    EXPECT_LE(exact, sampled + 1e-12) << "trial " << trial;
    EXPECT_GE(exact, sampled - resolution) << "trial " << trial;
  }
}

TEST(ClosestPointOnTriangleTest, EachVoronoiRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  // Face: projection straight down.
  TrianglePoint q = ClosestPointOnTriangle({0.2, 0.3, 0.7}, a, b, c);
  EXPECT_TRUE(q.point.isApprox(Eigen::Vector3d(0.2, 0.3, 0)));
  EXPECT_TRUE(q.barycentric.isApprox(Eigen::Vector3d(0.5, 0.2, 0.3)));
  // Vertices.
  EXPECT_TRUE(ClosestPointOnTriangle({-1, -1, 2}, a, b, c).point.isApprox(a));
  EXPECT_TRUE(ClosestPointOnTriangle({2, -0.5, 0}, a, b, c).point.isApprox(b));
  EXPECT_TRUE(ClosestPointOnTriangle({-0.5, 3, 1}, a, b, c).point.isApprox(c));
  // Edges ab, ac, bc.
  EXPECT_TRUE(
      ClosestPointOnTriangle({0.4, -2, 1}, a, b, c).point.isApprox(Eigen::Vector3d(0.4, 0, 0)));
  EXPECT_TRUE(
      ClosestPointOnTriangle({-3, 0.6, 0}, a, b, c).point.isApprox(Eigen::Vector3d(0, 0.6, 0)));
  q = ClosestPointOnTriangle({1, 1, 0.5}, a, b, c);
  EXPECT_TRUE(q.point.isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  EXPECT_TRUE(q.barycentric.isApprox(Eigen::Vector3d(0, 0.5, 0.5)));
}

TEST(ClosestPointOnTriangleTest, DegenerateTrianglesAreSegmentsOrPoints) {
  // Collinear corners: the triangle is the segment [0, 2] on x.
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
  TrianglePoint q = ClosestPointOnTriangle({1.5, 1, 0}, a, b, c);
  EXPECT_TRUE(q.point.isApprox(Eigen::Vector3d(1.5, 0, 0)));
  EXPECT_TRUE(q.point.allFinite());
  q = ClosestPointOnTriangle({3, 1, 0}, a, b, c);
  EXPECT_TRUE(q.point.isApprox(c));
  // All corners equal.
  q = ClosestPointOnTriangle({1, 2, 3}, a, a, a);
  EXPECT_TRUE(q.point.isApprox(a) || q.point.norm() < 1e-15);
  EXPECT_NEAR(q.barycentric.sum(), 1.0, 1e-12);
}

}  // namespace
}  // namespace sfsat
