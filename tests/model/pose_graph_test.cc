#include "tracker/model/pose_graph.h"

#include <gtest/gtest.h>

#include "core/geometry/rotation.h"
#include "tests/testing/turntable_test_scene.h"

namespace sfsat {
namespace {

using testing::TurntableMotion;

std::vector<Rigid3d> Truth(int n) {
  std::vector<Rigid3d> poses;
  for (int j = 0; j < n; ++j) poses.push_back(TurntableMotion(j, 36.0, Eigen::Vector2d(0.05, 0.1)));
  return poses;
}

RelativePoseEdge Edge(int from, int to, const Rigid3d& z) {
  RelativePoseEdge e;
  e.from = from;
  e.to = to;
  e.to_from_from = z;
  e.rotation_sigma_rad = DegToRad(0.1);
  e.translation_sigma_m = 1e-3;
  return e;
}

// Consistent edges: the graph returns the poses they imply from any start.
TEST(SolvePoseGraph, ConsistentEdgesGiveTheTruth) {
  const std::vector<Rigid3d> truth = Truth(10);
  std::vector<RelativePoseEdge> edges;
  for (int j = 1; j < 10; ++j) edges.push_back(Edge(j - 1, j, truth[j] * truth[j - 1].Inverse()));
  edges.push_back(Edge(9, 0, truth[9].Inverse()));
  std::vector<Rigid3d> poses(10);
  for (int j = 1; j < 10; ++j) poses[j] = TurntableMotion(j, 33.0, Eigen::Vector2d(0, 0));
  const Eigen::Vector3d centre(0, 0, 1);
  auto summary = SolvePoseGraph(edges, centre, PoseGraphOptions(), &poses);
  ASSERT_TRUE(summary.ok()) << summary.message();
  for (int j = 0; j < 10; ++j) {
    EXPECT_LT(GeodesicAngleRad(poses[j].rotation, truth[j].rotation), 1e-7) << j;
    EXPECT_LT((poses[j].translation - truth[j].translation).norm(), 1e-7) << j;
  }
  for (const RelativePoseEdge& e : edges) EXPECT_LT(EdgeError(e, poses, centre).rotation_rad, 1e-7);
}

// A loop whose edges each under-turn by 0.1 degrees: chained, the revolution
// misses by 1 degree; the graph spreads it so that no edge is off by more than
// its share, and with the reference edges every pose lands near the truth.
TEST(SolvePoseGraph, SpreadsTheLoopError) {
  const int n = 10;
  const std::vector<Rigid3d> truth = Truth(n);
  const Eigen::Quaterniond short_turn(Eigen::AngleAxisd(DegToRad(-0.1), Eigen::Vector3d::UnitZ()));
  std::vector<RelativePoseEdge> edges;
  for (int j = 1; j < n; ++j) {
    edges.push_back(
        Edge(j - 1, j,
             Rigid3d(short_turn, Eigen::Vector3d::Zero()) * truth[j] * truth[j - 1].Inverse()));
  }
  edges.push_back(
      Edge(n - 1, 0, Rigid3d(short_turn, Eigen::Vector3d::Zero()) * truth[n - 1].Inverse()));
  std::vector<Rigid3d> poses = truth;
  const Eigen::Vector3d centre(0.05, 0.1, 1);
  ASSERT_TRUE(SolvePoseGraph(edges, centre, PoseGraphOptions(), &poses).ok());
  for (const RelativePoseEdge& e : edges) {
    EXPECT_NEAR(RadToDeg(EdgeError(e, poses, centre).rotation_rad), 0.1, 0.01);
  }
  // With exact reference edges as well, the poses stay near the truth.
  std::vector<RelativePoseEdge> with_reference = edges;
  for (int j = 1; j < n; ++j) with_reference.push_back(Edge(0, j, truth[j]));
  poses = truth;
  ASSERT_TRUE(SolvePoseGraph(with_reference, centre, PoseGraphOptions(), &poses).ok());
  for (int j = 0; j < n; ++j) {
    EXPECT_LT(RadToDeg(GeodesicAngleRad(poses[j].rotation, truth[j].rotation)), 0.06) << j;
  }
}

TEST(SolvePoseGraph, BadEdgesAreErrors) {
  std::vector<Rigid3d> poses(3);
  EXPECT_EQ(SolvePoseGraph({}, Eigen::Vector3d::Zero(), PoseGraphOptions(), &poses).message(),
            "SolvePoseGraph: no edges");
  RelativePoseEdge e = Edge(0, 3, Rigid3d());
  EXPECT_NE(SolvePoseGraph({e}, Eigen::Vector3d::Zero(), PoseGraphOptions(), &poses)
                .message()
                .find("edges[0]: poses 0 -> 3 (expected two different poses in [0, 3))"),
            std::string::npos);
  e = Edge(0, 1, Rigid3d());
  e.translation_sigma_m = 0;
  EXPECT_NE(SolvePoseGraph({e}, Eigen::Vector3d::Zero(), PoseGraphOptions(), &poses)
                .message()
                .find("sigmas must be > 0"),
            std::string::npos);
}

}  // namespace
}  // namespace sfsat
