#include "tracker/model/part_cutting.h"

#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "core/skeleton/body_model.h"

namespace sfsat {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Occupied hull voxels within half a voxel of the plane through `point` with
// unit normal `normal`, and within `radius` of the point.
int64_t VoxelsCut(const VoxelGrid& hull, const Eigen::Vector3d& point,
                  const Eigen::Vector3d& normal, double radius) {
  const double v = hull.voxel_size_m;
  const Eigen::Vector3i lo = hull.VoxelOf(point - Eigen::Vector3d::Constant(radius));
  const Eigen::Vector3i hi = hull.VoxelOf(point + Eigen::Vector3d::Constant(radius));
  int64_t count = 0;
  for (int k = std::max(0, lo.z()); k <= std::min(hull.dims.z() - 1, hi.z()); ++k) {
    for (int j = std::max(0, lo.y()); j <= std::min(hull.dims.y() - 1, hi.y()); ++j) {
      for (int i = std::max(0, lo.x()); i <= std::min(hull.dims.x() - 1, hi.x()); ++i) {
        if (!hull.occupancy[hull.Index(i, j, k)]) continue;
        const Eigen::Vector3d d = hull.Center(i, j, k) - point;
        if (std::abs(d.dot(normal)) <= 0.5 * v && d.squaredNorm() <= radius * radius) ++count;
      }
    }
  }
  return count;
}

// The occupied hull voxels on a limb's side (the predicate, at voxel centres)
// connected to the voxel of the limb's distal joint through 6-neighbours: the
// limb, without whatever else lies beyond its plane (a thigh beside a hanging
// hand). A mask over the grid.
StatusOr<std::vector<uint8_t>> ConnectedSide(
    const VoxelGrid& hull, const Eigen::Vector3d& seed_point,
    const std::function<bool(const Eigen::Vector3d&)>& on_side, const std::string& limb) {
  const auto inside = [&](const Eigen::Vector3i& v) {
    return hull.Occupied(v.x(), v.y(), v.z()) && on_side(hull.Center(v));
  };
  // The seed: the joint's voxel, or the nearest qualifying voxel within 3 cm.
  const Eigen::Vector3i centre = hull.VoxelOf(seed_point);
  const int reach = std::max(1, static_cast<int>(std::ceil(0.03 / hull.voxel_size_m)));
  std::optional<Eigen::Vector3i> seed;
  double best = std::numeric_limits<double>::infinity();
  for (int dz = -reach; dz <= reach; ++dz) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const Eigen::Vector3i v = centre + Eigen::Vector3i(dx, dy, dz);
        const double d = Eigen::Vector3i(dx, dy, dz).cast<double>().squaredNorm();
        if (d < best && inside(v)) {
          best = d;
          seed = v;
        }
      }
    }
  }
  if (!seed) {
    std::ostringstream where;
    where.precision(3);
    where << "(" << seed_point.x() << ", " << seed_point.y() << ", " << seed_point.z() << ")";
    return Status::Error("part cutting: no hull voxel within 3 cm of the " + limb + "'s joint " +
                         where.str() + " m lies on the limb's side of its plane (" +
                         std::to_string(hull.voxel_size_m * 1e3).substr(0, 4) +
                         " mm voxels): the joint is outside the body, or the plane cuts the "
                         "limb off above it");
  }
  std::vector<uint8_t> mask(hull.occupancy.size(), 0);
  std::deque<Eigen::Vector3i> queue = {*seed};
  mask[hull.Index(seed->x(), seed->y(), seed->z())] = 1;
  const Eigen::Vector3i steps[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  while (!queue.empty()) {
    const Eigen::Vector3i v = queue.front();
    queue.pop_front();
    for (const Eigen::Vector3i& step : steps) {
      const Eigen::Vector3i n = v + step;
      if (!hull.InBounds(n.x(), n.y(), n.z())) continue;
      uint8_t& seen = mask[hull.Index(n.x(), n.y(), n.z())];
      if (seen || !inside(n)) continue;
      seen = 1;
      queue.push_back(n);
    }
  }
  return mask;
}

StatusOr<ArmCut> SweepArmPlane(const VoxelGrid& hull, const Eigen::Vector3d& shoulder,
                               const Eigen::Vector3d& elbow, const Eigen::Vector3d& out,
                               const Eigen::Vector3d& up, const PartCuttingOptions& options,
                               const std::string& arm) {
  ArmCut best;
  best.voxels_cut = -1;
  best.sweep.clear();
  const double upper_arm = (elbow - shoulder).norm();
  for (double a = options.arm_sweep_min_deg; a <= options.arm_sweep_max_deg + 1e-9;
       a += options.arm_sweep_step_deg) {
    const Eigen::Vector3d n = std::cos(a * kDegToRad) * out + std::sin(a * kDegToRad) * up;
    // The plane keeps the elbow, and so the upper arm, on the arm's side.
    if ((elbow - shoulder).dot(n) < options.arm_min_elbow_clearance * upper_arm) continue;
    const int64_t cut = VoxelsCut(hull, shoulder, n, options.arm_cut_radius_m);
    best.sweep.push_back({a, cut});
    // Ties keep the plane nearest to the vertical.
    if (best.voxels_cut < 0 || cut < best.voxels_cut ||
        (cut == best.voxels_cut && std::abs(a) < std::abs(best.angle_deg))) {
      best.angle_deg = a;
      best.normal = n;
      best.voxels_cut = cut;
    }
  }
  if (best.voxels_cut < 0) {
    return Status::Error("part cutting: no plane of the " + arm +
                         "'s sweep keeps its elbow on the "
                         "arm's side (is the elbow above the shoulder?)");
  }
  return best;
}

}  // namespace

Status PartCuttingOptions::Check() const {
  if (!(arm_sweep_min_deg >= -90 && arm_sweep_max_deg <= 90 &&
        arm_sweep_min_deg <= arm_sweep_max_deg)) {
    return Status::Error("arm_sweep_min_deg, arm_sweep_max_deg: expected -90 <= min <= max <= 90");
  }
  if (!(arm_sweep_step_deg > 0)) return Status::Error("arm_sweep_step_deg: expected > 0");
  if (!(arm_cut_radius_m > 0 && arm_cut_radius_m <= 1)) {
    return Status::Error("arm_cut_radius_m: expected a distance in (0, 1] m");
  }
  if (!(arm_min_elbow_clearance >= 0 && arm_min_elbow_clearance < 1)) {
    return Status::Error("arm_min_elbow_clearance: expected a fraction in [0, 1)");
  }
  if (!(arm_min_lateral_fraction >= 0 && arm_min_lateral_fraction <= 1)) {
    return Status::Error("arm_min_lateral_fraction: expected a fraction in [0, 1]");
  }
  if (!(leg_plane_deg >= 0 && leg_plane_deg <= 90)) {
    return Status::Error("leg_plane_deg: expected an angle in [0, 90] degrees");
  }
  return Status::Ok();
}

StatusOr<PartCutting> CutIntoParts(const VoxelGrid& hull,
                                   const std::vector<Eigen::Vector3d>& points,
                                   const SkeletonJoints& joints, const BodyAxes& axes,
                                   const PartCuttingOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("part cutting options"));
  for (const std::string& role : LimbJointRoles()) {
    if (!joints.count(role)) return Status::Error("part cutting: no " + role + " joint");
  }
  if (hull.num_voxels() == 0 || !(hull.voxel_size_m > 0)) {
    return Status::Error("part cutting: the hull has no voxels");
  }
  const auto at = [&](const char* role) { return joints.at(role).centre_m; };
  const Eigen::Vector3d shoulder_mid = 0.5 * (at("left_shoulder") + at("right_shoulder"));
  const Eigen::Vector3d hip_mid = 0.5 * (at("left_hip") + at("right_hip"));

  struct Limb {
    int upper, lower;  // part ids
    Eigen::Vector3d proximal, distal, out, normal;
    double min_lateral = 0;
  };
  PartCutting cut;
  SFSAT_ASSIGN_OR_RETURN(cut.left_arm, SweepArmPlane(hull, at("left_shoulder"), at("left_elbow"),
                                                     axes.left, axes.up, options, "left arm"));
  SFSAT_ASSIGN_OR_RETURN(cut.right_arm, SweepArmPlane(hull, at("right_shoulder"), at("right_elbow"),
                                                      -axes.left, axes.up, options, "right arm"));
  const double tilt = options.leg_plane_deg * kDegToRad;
  cut.left_leg_normal = -std::cos(tilt) * axes.up + std::sin(tilt) * axes.left;
  cut.right_leg_normal = -std::cos(tilt) * axes.up - std::sin(tilt) * axes.left;
  const auto part = [](BodyPart p) { return static_cast<int>(p); };
  const auto lateral = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& mid,
                           const Eigen::Vector3d& out) { return (x - mid).dot(out); };
  const Limb arms[2] = {
      {part(BodyPart::kLeftUpperArm), part(BodyPart::kLeftLowerArm), at("left_shoulder"),
       at("left_elbow"), axes.left, cut.left_arm.normal,
       options.arm_min_lateral_fraction * lateral(at("left_shoulder"), shoulder_mid, axes.left)},
      {part(BodyPart::kRightUpperArm), part(BodyPart::kRightLowerArm), at("right_shoulder"),
       at("right_elbow"), -axes.left, cut.right_arm.normal,
       options.arm_min_lateral_fraction * lateral(at("right_shoulder"), shoulder_mid, -axes.left)}};
  const Limb legs[2] = {{part(BodyPart::kLeftThigh), part(BodyPart::kLeftShin), at("left_hip"),
                         at("left_knee"), axes.left, cut.left_leg_normal, 0.0},
                        {part(BodyPart::kRightThigh), part(BodyPart::kRightShin), at("right_hip"),
                         at("right_knee"), -axes.left, cut.right_leg_normal, 0.0}};
  // A limb point on the distal side of the plane through the distal joint,
  // perpendicular to the proximal bone, is on the lower part.
  const auto split = [](const Limb& limb, const Eigen::Vector3d& x) {
    return (x - limb.distal).dot((limb.distal - limb.proximal).normalized()) > 0 ? limb.lower
                                                                                 : limb.upper;
  };
  // Each limb's voxels: the arms first, then the legs among the rest.
  const char* names[4] = {"left arm", "right arm", "left leg", "right leg"};
  std::vector<std::vector<uint8_t>> masks;
  for (int a = 0; a < 2; ++a) {
    const Limb& arm = arms[a];
    SFSAT_ASSIGN_OR_RETURN(std::vector<uint8_t> mask,
                           ConnectedSide(
                               hull, arm.distal,
                               [&](const Eigen::Vector3d& x) {
                                 return (x - arm.proximal).dot(arm.normal) > 0 &&
                                        lateral(x, shoulder_mid, arm.out) > arm.min_lateral;
                               },
                               names[a]));
    masks.push_back(std::move(mask));
  }
  for (int l = 0; l < 2; ++l) {
    const Limb& leg = legs[l];
    SFSAT_ASSIGN_OR_RETURN(std::vector<uint8_t> mask,
                           ConnectedSide(
                               hull, leg.distal,
                               [&](const Eigen::Vector3d& x) {
                                 const int64_t index = [&] {
                                   const Eigen::Vector3i v = hull.VoxelOf(x);
                                   return hull.Index(v.x(), v.y(), v.z());
                                 }();
                                 return !masks[0][index] && !masks[1][index] &&
                                        (x - leg.proximal).dot(leg.normal) > 0 &&
                                        lateral(x, hip_mid, leg.out) > 0;
                               },
                               names[2 + l]));
    masks.push_back(std::move(mask));
  }
  const Limb* limbs[4] = {&arms[0], &arms[1], &legs[0], &legs[1]};
  cut.part_ids.assign(points.size(), part(BodyPart::kTorso));
  cut.points_per_part.assign(kNumBodyParts + 1, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& x = points[i];
    int id = part(BodyPart::kTorso);
    const Eigen::Vector3i v = hull.VoxelOf(x);
    if (hull.InBounds(v.x(), v.y(), v.z())) {
      const int64_t index = hull.Index(v.x(), v.y(), v.z());
      for (int l = 0; l < 4; ++l) {
        if (masks[l][index]) {
          id = split(*limbs[l], x);
          break;
        }
      }
    }
    cut.part_ids[i] = id;
    ++cut.points_per_part[id - 1];
  }
  return cut;
}

void SplitTrunkAtSpine(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& spine,
                       const BodyAxes& axes, PartCutting* cut) {
  const int torso = static_cast<int>(BodyPart::kTorso);
  if (cut->points_per_part.size() < static_cast<size_t>(kNumBodyParts) + 1) {
    cut->points_per_part.resize(kNumBodyParts + 1, 0);
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (cut->part_ids[i] != torso || (points[i] - spine).dot(axes.up) < 0) continue;
    cut->part_ids[i] = kFirstTrunkSegmentPartId;
    --cut->points_per_part[torso - 1];
    ++cut->points_per_part[kNumBodyParts];
  }
}

}  // namespace sfsat
