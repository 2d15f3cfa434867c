#include "metrics/track/similarity_alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace sfsat {
namespace {

std::vector<Eigen::Vector3d> RandomPoints(std::mt19937* rng, int n) {
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(g(*rng), g(*rng), g(*rng));
  return points;
}

double SumSquares(const SimilarityTransform& s, const std::vector<Eigen::Vector3d>& from,
                  const std::vector<Eigen::Vector3d>& to) {
  double sum = 0;
  for (size_t i = 0; i < from.size(); ++i) sum += (s * from[i] - to[i]).squaredNorm();
  return sum;
}

TEST(SimilarityAlignmentTest, RecoversAKnownSimilarity) {
  std::mt19937 rng(3);
  const std::vector<Eigen::Vector3d> from = RandomPoints(&rng, 14);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(2.5, Eigen::Vector3d(-1, 0.3, 2).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> to;
  for (const Eigen::Vector3d& x : from) to.push_back(0.8 * (r * x) + Eigen::Vector3d(1, 2, 3));
  const std::optional<SimilarityTransform> s = AlignSimilarity(from, to);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->scale, 0.8, 1e-12);
  EXPECT_LT((s->rotation - r).norm(), 1e-12);
  EXPECT_LT((s->translation - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  EXPECT_NEAR(s->rotation.determinant(), 1.0, 1e-12);
}

TEST(SimilarityAlignmentTest, IsTheLeastSquaresOptimumAgainstRandomPerturbations) {
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  const std::vector<Eigen::Vector3d> from = RandomPoints(&rng, 10);
  std::vector<Eigen::Vector3d> to;
  for (const Eigen::Vector3d& x : from) {
    to.push_back(1.3 * x + Eigen::Vector3d(g(rng), g(rng), g(rng)) * 0.3);  // noisy
  }
  const std::optional<SimilarityTransform> best = AlignSimilarity(from, to);
  ASSERT_TRUE(best.has_value());
  const double optimum = SumSquares(*best, from, to);
  // Brute force around the optimum: no nearby similarity does better.
  for (int trial = 0; trial < 500; ++trial) {
    const double step = trial < 250 ? 1e-2 : 1e-4;
    SimilarityTransform s = *best;
    s.scale *= 1 + step * g(rng);
    s.rotation = Eigen::AngleAxisd(step * std::abs(g(rng)),
                                   Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized())
                     .toRotationMatrix() *
                 s.rotation;
    s.translation += step * Eigen::Vector3d(g(rng), g(rng), g(rng));
    EXPECT_GE(SumSquares(s, from, to), optimum - 1e-12) << trial;
  }
}

TEST(SimilarityAlignmentTest, RejectsDegenerateInput) {
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  EXPECT_FALSE(AlignSimilarity(line, line).has_value());
  EXPECT_FALSE(AlignSimilarity({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}).has_value());
  std::vector<Eigen::Vector3d> plane = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_TRUE(AlignSimilarity(plane, plane).has_value());
  EXPECT_FALSE(AlignSimilarity(plane, line).has_value());
}

}  // namespace
}  // namespace sfsat
