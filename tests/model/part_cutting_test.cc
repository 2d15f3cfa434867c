// The cutting planes on a voxelised stick figure with known parts: capsules for
// the torso, the head and each limb segment, joints at the segments' ends, the
// arms hanging 30 degrees out and the hands beside the thighs (as the default
// avatar stands). Every surface voxel away from the joints must get its
// capsule's part.
#include "tracker/model/part_cutting.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "core/skeleton/body_model.h"

namespace sfsat {
namespace {

struct Capsule {
  Eigen::Vector3d a, b;
  double radius;
  BodyPart part;
  double SignedDistance(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d ab = b - a;
    const double s = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (x - (a + s * ab)).norm() - radius;
  }
};

struct StickFigure {
  VoxelGrid grid;
  std::vector<Eigen::Vector3d> points;  // surface voxel centres
  std::vector<int> true_part;
  SkeletonJoints joints;
};

StickFigure MakeStickFigure() {
  StickFigure f;
  const auto joint = [&](const char* role, JointKind kind, const Eigen::Vector3d& c) {
    f.joints[role] = SkeletonJoint{kind, c, Eigen::Vector3d::UnitX()};
  };
  std::vector<Capsule> capsules = {
      {{0, 0, 0.95}, {0, 0, 1.42}, 0.15, BodyPart::kTorso},
      {{0, 0, 1.58}, {0, 0, 1.66}, 0.1, BodyPart::kTorso},  // head
  };
  for (double side : {-1.0, 1.0}) {  // -1: left (-X)
    const bool left = side < 0;
    const Eigen::Vector3d shoulder(0.19 * side, 0, 1.42), elbow(0.33 * side, 0, 1.16),
        hand(0.46 * side, 0, 0.9), hip(0.09 * side, 0, 0.93), knee(0.12 * side, 0, 0.5),
        ankle(0.14 * side, 0, 0.08);
    capsules.push_back(
        {shoulder, elbow, 0.045, left ? BodyPart::kLeftUpperArm : BodyPart::kRightUpperArm});
    capsules.push_back(
        {elbow, hand, 0.04, left ? BodyPart::kLeftLowerArm : BodyPart::kRightLowerArm});
    capsules.push_back({hip, knee, 0.07, left ? BodyPart::kLeftThigh : BodyPart::kRightThigh});
    capsules.push_back({knee, ankle, 0.05, left ? BodyPart::kLeftShin : BodyPart::kRightShin});
    const std::string s = left ? "left_" : "right_";
    joint((s + "shoulder").c_str(), JointKind::kBall, shoulder);
    joint((s + "elbow").c_str(), JointKind::kHinge, elbow);
    joint((s + "hip").c_str(), JointKind::kBall, hip);
    joint((s + "knee").c_str(), JointKind::kHinge, knee);
  }
  VoxelGrid& g = f.grid;
  g.voxel_size_m = 0.005;
  g.origin_in_world = Eigen::Vector3d(-0.6, -0.25, 0.0);
  g.dims = Eigen::Vector3i(241, 101, 361);
  g.occupancy.assign(g.num_voxels(), 0);
  std::vector<int> part(g.num_voxels(), 0);
  for (int k = 0; k < g.dims.z(); ++k) {
    for (int j = 0; j < g.dims.y(); ++j) {
      for (int i = 0; i < g.dims.x(); ++i) {
        const Eigen::Vector3d x = g.Center(i, j, k);
        double best = std::numeric_limits<double>::infinity();
        for (const Capsule& c : capsules) {
          const double d = c.SignedDistance(x);
          if (d < best) {
            best = d;
            part[g.Index(i, j, k)] = static_cast<int>(c.part);
          }
        }
        g.occupancy[g.Index(i, j, k)] = best <= 0;
      }
    }
  }
  for (int k = 0; k < g.dims.z(); ++k) {
    for (int j = 0; j < g.dims.y(); ++j) {
      for (int i = 0; i < g.dims.x(); ++i) {
        if (!g.Occupied(i, j, k)) continue;
        const bool surface = !g.Occupied(i + 1, j, k) || !g.Occupied(i - 1, j, k) ||
                             !g.Occupied(i, j + 1, k) || !g.Occupied(i, j - 1, k) ||
                             !g.Occupied(i, j, k + 1) || !g.Occupied(i, j, k - 1);
        if (!surface) continue;
        f.points.push_back(g.Center(i, j, k));
        f.true_part.push_back(part[g.Index(i, j, k)]);
      }
    }
  }
  return f;
}

TEST(CutIntoParts, GivesEverySurfaceVoxelAwayFromTheJointsItsPart) {
  const StickFigure f = MakeStickFigure();
  StatusOr<BodyAxes> axes = BodyAxesOf(f.joints);
  ASSERT_TRUE(axes.ok()) << axes.message();
  StatusOr<PartCutting> cut = CutIntoParts(f.grid, f.points, f.joints, *axes, PartCuttingOptions());
  ASSERT_TRUE(cut.ok()) << cut.message();
  ASSERT_EQ(cut->part_ids.size(), f.points.size());
  int far = 0, far_right = 0;
  std::vector<int> per_part(kNumBodyParts, 0);
  for (size_t i = 0; i < f.points.size(); ++i) {
    ++per_part[cut->part_ids[i] - 1];
    double nearest_joint = std::numeric_limits<double>::infinity();
    for (const auto& [role, joint] : f.joints) {
      nearest_joint = std::min(nearest_joint, (f.points[i] - joint.centre_m).norm());
    }
    if (nearest_joint < 0.1) continue;  // the boundaries near the joints are a definition
    ++far;
    far_right += cut->part_ids[i] == f.true_part[i];
  }
  ASSERT_GT(far, 10000);
  // The groin and the armpit are a matter of definition (capsules here, planes there).
  EXPECT_GT(static_cast<double>(far_right) / far, 0.95) << far_right << " of " << far;
  for (int p = 0; p < kNumBodyParts; ++p) EXPECT_GT(per_part[p], 300) << PartTable()[p].name;
  // The sweep prefers the plane through the armpit gap, not one through the torso.
  EXPECT_GT(cut->left_arm.sweep.size(), 10u);
  EXPECT_LT(cut->left_arm.voxels_cut, cut->left_arm.sweep.back().second);
}

TEST(CutIntoParts, RefusesAnElbowOutsideTheBody) {
  StickFigure f = MakeStickFigure();
  f.joints["left_elbow"].centre_m = Eigen::Vector3d(-0.55, 0.2, 1.16);
  StatusOr<BodyAxes> axes = BodyAxesOf(f.joints);
  ASSERT_TRUE(axes.ok());
  StatusOr<PartCutting> cut = CutIntoParts(f.grid, f.points, f.joints, *axes, PartCuttingOptions());
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(
      cut.message().find("no hull voxel within 3 cm of the left arm's joint (-0.55, 0.2, 1.16)"),
      std::string::npos)
      << cut.message();
}

TEST(SplitTrunkAtSpine, MovesTheTorsoAboveTheSpineToTheSegment) {
  const StickFigure f = MakeStickFigure();
  StatusOr<BodyAxes> axes = BodyAxesOf(f.joints);
  ASSERT_TRUE(axes.ok());
  StatusOr<PartCutting> cut = CutIntoParts(f.grid, f.points, f.joints, *axes, PartCuttingOptions());
  ASSERT_TRUE(cut.ok());
  const int torso_before = cut->points_per_part[0];
  SplitTrunkAtSpine(f.points, Eigen::Vector3d(0, 0, 1.1), *axes, &*cut);
  for (size_t i = 0; i < f.points.size(); ++i) {
    if (cut->part_ids[i] == kFirstTrunkSegmentPartId) EXPECT_GE(f.points[i].z(), 1.1);
    if (cut->part_ids[i] == 1) EXPECT_LT(f.points[i].z(), 1.1);
  }
  EXPECT_EQ(cut->points_per_part[0] + cut->points_per_part[kNumBodyParts], torso_before);
  EXPECT_GT(cut->points_per_part[kNumBodyParts], 1000);
}

}  // namespace
}  // namespace sfsat
