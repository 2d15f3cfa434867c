#include "tracker/track/part_collisions.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "tracker/track/csp_segmentation.h"

namespace sfsat {

Status PartCollisionOptions::Check() const {
  if (!(voxel_size_m >= 0.002 && voxel_size_m <= 0.1)) {
    return Status::Error("voxel_size_m: expected a size in [0.002, 0.1] metres");
  }
  if (closing_voxels < 0 || closing_voxels > 3) {
    return Status::Error("closing_voxels: expected 0 to 3");
  }
  if (!(max_point_distance_m > 0)) return Status::Error("max_point_distance_m: expected > 0");
  if (erosion_voxels < 0 || erosion_voxels > 5) {
    return Status::Error("erosion_voxels: expected 0 to 5");
  }
  if (!(joint_exclusion_m >= 0)) return Status::Error("joint_exclusion_m: expected >= 0");
  if (min_points < 1) return Status::Error("min_points: expected >= 1");
  if (!(min_fraction >= 0 && min_fraction <= 1)) {
    return Status::Error("min_fraction: expected a fraction in [0, 1]");
  }
  return Status::Ok();
}

StatusOr<PartCollisionChecker> PartCollisionChecker::Build(const ArticulatedModel& model,
                                                           const KinematicChain& chain,
                                                           const PartCollisionOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("PartCollisionChecker options"));
  PartCollisionChecker checker;
  checker.options_ = options;
  if (model.points.empty()) return Status::Error("PartCollisionChecker: the model has no points");

  // The body's solid at the reference pose: voxelise the surface points (the
  // model's surface is closed, and points closer than a voxel leave no gap), flood
  // the outside from the grid's border, and keep everything the flood did not reach.
  const double voxel = options.voxel_size_m;
  Eigen::AlignedBox3d box;
  for (const ModelPoint& p : model.points) box.extend(p.position_in_reference_m);
  const Eigen::Vector3d origin = box.min() - Eigen::Vector3d::Constant(2 * voxel);
  const Eigen::Vector3i dims = ((box.max() - box.min()) / voxel).array().ceil().cast<int>() + 5;
  checker.origin_ = origin;
  checker.dims_ = dims;
  const int64_t num_voxels = int64_t(dims.x()) * dims.y() * dims.z();
  if (num_voxels > 200'000'000) {
    return Status::Error("PartCollisionChecker: the model spans too many voxels at voxel_size_m");
  }
  const auto index = [&](int i, int j, int k) {
    return i + int64_t(dims.x()) * (j + int64_t(dims.y()) * k);
  };
  const auto voxel_of = [&](const Eigen::Vector3d& p) -> Eigen::Vector3i {
    const Eigen::Vector3d q = (p - origin) / voxel;
    return Eigen::Vector3i(int(std::floor(q.x() + 0.5)), int(std::floor(q.y() + 0.5)),
                           int(std::floor(q.z() + 0.5)));
  };
  enum : uint8_t { kUnknown = 0, kSurface = 1, kOutside = 2 };
  std::vector<uint8_t> state(num_voxels, kUnknown);
  for (const ModelPoint& p : model.points) {
    const Eigen::Vector3i v = voxel_of(p.position_in_reference_m);
    state[index(v.x(), v.y(), v.z())] = kSurface;
  }
  // Closing: the surface marks are dilated by closing_voxels before the flood (a
  // surface sampled about as densely as the voxel leaves 6-connected gaps through
  // which the flood would reach every interior voxel), and the outside is grown
  // back by as much after it, so the solid keeps its size.
  const int c = options.closing_voxels;
  const auto in_bounds = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < dims.x() && j < dims.y() && k < dims.z();
  };
  // Sets every voxel within a cube of radius r around a `from` voxel to `to` when
  // it is currently `over`.
  const auto grow = [&](uint8_t from, uint8_t over, uint8_t to, int r) {
    if (r == 0) return;
    const std::vector<uint8_t> before = state;
    for (int k = 0; k < dims.z(); ++k) {
      for (int j = 0; j < dims.y(); ++j) {
        for (int i = 0; i < dims.x(); ++i) {
          if (before[index(i, j, k)] != from) continue;
          for (int dk = -r; dk <= r; ++dk) {
            for (int dj = -r; dj <= r; ++dj) {
              for (int di = -r; di <= r; ++di) {
                if (!in_bounds(i + di, j + dj, k + dk)) continue;
                uint8_t& s = state[index(i + di, j + dj, k + dk)];
                if (s == over) s = to;
              }
            }
          }
        }
      }
    }
  };
  grow(kSurface, kUnknown, kSurface, c);
  std::vector<Eigen::Vector3i> stack = {Eigen::Vector3i(0, 0, 0)};
  state[0] = kOutside;
  while (!stack.empty()) {
    const Eigen::Vector3i v = stack.back();
    stack.pop_back();
    for (int axis = 0; axis < 3; ++axis) {
      for (int step : {-1, 1}) {
        Eigen::Vector3i n = v;
        n[axis] += step;
        if (n[axis] < 0 || n[axis] >= dims[axis]) continue;
        uint8_t& s = state[index(n.x(), n.y(), n.z())];
        if (s != kUnknown) continue;
        s = kOutside;
        stack.push_back(n);
      }
    }
  }
  grow(kOutside, kSurface, kOutside, c);
  if (std::find(state.begin(), state.end(), kUnknown) == state.end()) {
    return Status::Error(
        "PartCollisionChecker: the model's surface points enclose no interior at voxel_size_m " +
        std::to_string(voxel) + " with closing_voxels " + std::to_string(c) +
        " (the surface has holes wider than the closing): raise collisions.closing_voxels or "
        "collisions.voxel_size_m");
  }

  const size_t stride = std::max<size_t>(1, model.points.size() / 6000);
  std::vector<Eigen::Vector3d> point_positions;
  std::vector<int> point_parts;
  checker.part_points_.resize(chain.num_parts());
  for (size_t i = 0; i < model.points.size(); i += stride) {
    const ModelPoint& p = model.points[i];
    point_positions.push_back(p.position_in_reference_m);
    point_parts.push_back(p.part_id);
    const int part = chain.PartIndex(p.part_id);
    if (part >= 0) checker.part_points_[part].push_back(p.position_in_reference_m);
  }
  std::vector<Eigen::Vector3d> centres;
  std::vector<int64_t> centre_index;
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        if (state[index(i, j, k)] == kOutside) continue;
        centres.push_back(origin + voxel * Eigen::Vector3d(i, j, k));
        centre_index.push_back(index(i, j, k));
      }
    }
  }
  CspSegmentationOptions nearest;
  nearest.max_distance_m = options.max_point_distance_m;
  nearest.ambiguity_ratio = 1.0;  // every voxel takes its nearest part
  const std::vector<int> voxel_part_ids =
      SegmentCspsByNearestModelPoint(point_positions, point_parts, centres, nearest);
  std::vector<uint8_t> label(num_voxels, 0);
  for (size_t v = 0; v < centres.size(); ++v) {
    if (voxel_part_ids[v] <= 0) continue;
    const int part = chain.PartIndex(voxel_part_ids[v]);
    if (part >= 0) label[centre_index[v]] = static_cast<uint8_t>(part + 1);
  }

  // Erode: a voxel stays when its whole (2e+1)^3 neighbourhood has its label.
  const int e = options.erosion_voxels;
  checker.solid_label_.assign(label.size(), 0);
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        const uint8_t l = label[index(i, j, k)];
        if (l == 0) continue;
        bool keep = true;
        for (int dk = -e; dk <= e && keep; ++dk) {
          for (int dj = -e; dj <= e && keep; ++dj) {
            for (int di = -e; di <= e && keep; ++di) {
              keep = in_bounds(i + di, j + dj, k + dk) && label[index(i + di, j + dj, k + dk)] == l;
            }
          }
        }
        if (keep) checker.solid_label_[index(i, j, k)] = l;
      }
    }
  }
  for (int part = 0; part < chain.num_parts(); ++part) {
    if (checker.part_points_[part].empty()) continue;
    if (checker.SolidVoxelCount(part) == 0) {
      return Status::Error("PartCollisionChecker: part " + std::to_string(chain.part_id(part)) +
                           " has no solid voxel left after erosion_voxels " + std::to_string(e) +
                           " at voxel_size_m " + std::to_string(voxel) +
                           " (thinner than the erosion, or its surface is not closed)");
    }
  }

  // Pairs and the joints they share.
  const auto joint_of = [&](int part) {
    const int joint = model.FindJointOfPart(chain.part_id(part));
    return model.joints[joint].position_in_reference_m;
  };
  for (int a = 1; a < chain.num_parts(); ++a) {
    for (int b = 0; b < a; ++b) {
      std::vector<Eigen::Vector3d> shared;
      const bool adjacent = chain.parent(a) == b || chain.parent(b) == a;
      if (chain.IsTrunk(a) && chain.IsTrunk(b)) {
        continue;  // one body (the torso and its trunk segments)
      } else if (chain.IsTrunk(a) || chain.IsTrunk(b)) {
        if (adjacent) shared.push_back(joint_of(chain.parent(a) == b ? a : b));
      } else if (chain.LimbRoot(a) == chain.LimbRoot(b)) {
        if (!adjacent) continue;  // same limb, not adjacent
        shared.push_back(joint_of(chain.parent(a) == b ? a : b));
      }
      checker.pairs_.emplace_back(a, b);
      checker.shared_joints_.push_back(shared);
    }
  }
  return checker;
}

bool PartCollisionChecker::InsideSolid(int part, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - origin_) / options_.voxel_size_m;
  const int i = static_cast<int>(std::floor(q.x() + 0.5));
  const int j = static_cast<int>(std::floor(q.y() + 0.5));
  const int k = static_cast<int>(std::floor(q.z() + 0.5));
  if (i < 0 || j < 0 || k < 0 || i >= dims_.x() || j >= dims_.y() || k >= dims_.z()) return false;
  return solid_label_[i + int64_t(dims_.x()) * (j + int64_t(dims_.y()) * k)] == part + 1;
}

std::vector<PartCollision> PartCollisionChecker::FindCollisions(
    const std::vector<Rigid3d>& part_transforms) const {
  std::vector<PartCollision> collisions;
  for (size_t n = 0; n < pairs_.size(); ++n) {
    const auto [a, b] = pairs_[n];
    int worst = 0;
    for (const auto& [from, into] : {std::pair<int, int>(a, b), std::pair<int, int>(b, a)}) {
      // Points of `from` in the reference frame of `into`: M_into^-1 M_from X.
      const Rigid3d into_from = part_transforms[into].Inverse() * part_transforms[from];
      int inside = 0, tested = 0;
      for (const Eigen::Vector3d& x : part_points_[from]) {
        bool excluded = false;
        for (const Eigen::Vector3d& joint : shared_joints_[n]) {
          // The shared joint moves with both parts: test against its position on `from`.
          if ((x - joint).norm() < options_.joint_exclusion_m) excluded = true;
        }
        if (excluded) continue;
        ++tested;
        if (InsideSolid(into, into_from * x)) ++inside;
      }
      const int needed = std::max(options_.min_points,
                                  static_cast<int>(std::ceil(options_.min_fraction * tested)));
      if (inside >= needed) worst = std::max(worst, inside);
    }
    if (worst > 0) collisions.push_back({a, b, worst});
  }
  return collisions;
}

int64_t PartCollisionChecker::SolidVoxelCount(int part) const {
  return std::count(solid_label_.begin(), solid_label_.end(), static_cast<uint8_t>(part + 1));
}

std::string CollisionName(const ArticulatedModel& model, const KinematicChain& chain,
                          const PartCollision& collision) {
  const auto name = [&](int part) {
    const int index = model.FindPart(chain.part_id(part));
    return index >= 0 ? model.parts[index].name : std::to_string(chain.part_id(part));
  };
  return name(collision.part_a) + "-" + name(collision.part_b);
}

}  // namespace sfsat
