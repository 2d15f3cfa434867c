#include "scenarios/bvh/retarget.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/geometry/rotation.h"
#include "core/skeleton/body_model.h"
#include "core/skeleton/hinge_axis.h"
#include "core/skeleton/pose_builder.h"
#include "scenarios/bvh/hinge_projection.h"

namespace sfsat {
namespace {

// The bone of a role runs from its joint to the joint of this child role.
const std::map<std::string, std::string>& CanonicalChildRole() {
  static const std::map<std::string, std::string> kChild = {
      {"pelvis", "spine"},
      {"spine", "chest"},
      {"chest", "neck"},
      {"neck", "head"},
      {"left_clavicle", "left_shoulder"},
      {"left_shoulder", "left_elbow"},
      {"left_elbow", "left_wrist"},
      {"right_clavicle", "right_shoulder"},
      {"right_shoulder", "right_elbow"},
      {"right_elbow", "right_wrist"},
      {"left_hip", "left_knee"},
      {"left_knee", "left_ankle"},
      {"left_ankle", "left_toe"},
      {"right_hip", "right_knee"},
      {"right_knee", "right_ankle"},
      {"right_ankle", "right_toe"},
  };
  return kChild;
}

constexpr double kMinBoneLength = 1e-9;

struct MappedRole {
  std::string role;
  int target = -1;  // joint index in the target skeleton
  int bvh = -1;     // joint index in the BVH
};

// Horizontal facing of a subject from its left and right joints: (l - r) x up.
Eigen::Vector3d Facing(const Eigen::Vector3d& left, const Eigen::Vector3d& right) {
  Eigen::Vector3d f = (left - right).cross(Eigen::Vector3d::UnitZ());
  f.z() = 0.0;
  return f;
}

double Percentile(std::vector<double> values, double percent) {
  std::sort(values.begin(), values.end());
  const double pos = percent / 100.0 * static_cast<double>(values.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(i + 1, values.size() - 1);
  const double w = pos - static_cast<double>(i);
  return values[i] * (1.0 - w) + values[j] * w;
}

// The mapped roles with their target and BVH joints.
struct RoleMapping {
  std::vector<MappedRole> mapped;
  std::map<std::string, int> role_index;  // role -> index into mapped
  std::vector<int> mapped_at_target;      // per target joint: index into mapped, -1 if none

  const MappedRole* Find(const std::string& role) const {
    auto it = role_index.find(role);
    return it == role_index.end() ? nullptr : &mapped[it->second];
  }
};

// Resolves options.role_to_bvh_joint against both skeletons; roles the target
// lacks go to ignored_roles.
StatusOr<RoleMapping> ResolveRoleMapping(const BvhMotion& bvh, const Skeleton& target,
                                         const RetargetOptions& options,
                                         std::vector<std::string>* ignored_roles) {
  RoleMapping mapping;
  for (const auto& [role, name] : options.role_to_bvh_joint) {
    const int t = target.FindRole(role);
    if (t < 0) {
      if (role == "pelvis") {
        return Status::Error("RetargetBvh: the target skeleton has no joint with role 'pelvis'");
      }
      ignored_roles->push_back(role);
      continue;
    }
    const int b = bvh.FindJoint(name);
    if (b < 0) {
      return Status::Error("RetargetBvh: role '" + role + "' maps to BVH joint '" + name +
                           "', which the BVH does not have");
    }
    if (bvh.joints[b].is_end_site) {
      return Status::Error("RetargetBvh: role '" + role + "' maps to '" + name +
                           "', an End Site (it has no rotation)");
    }
    mapping.role_index[role] = static_cast<int>(mapping.mapped.size());
    mapping.mapped.push_back({role, t, b});
  }
  mapping.mapped_at_target.assign(target.num_joints(), -1);
  for (size_t k = 0; k < mapping.mapped.size(); ++k) {
    mapping.mapped_at_target[mapping.mapped[k].target] = static_cast<int>(k);
  }
  return mapping;
}

// Both rest poses in sfsat world axes (step 1 of the header comment).
struct RestPoses {
  std::vector<Rigid3d> bvh_rest;                    // BvhWorldFromJoint at rest, file axes
  std::vector<Eigen::Vector3d> bvh_rest_pos;        // BVH joints at rest, sfsat world, turned
  std::vector<Eigen::Vector3d> target_rest_pos;     // target joints at rest
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();  // BVH axes -> sfsat world (axes, turn)
};

// The rest poses, and the turn about +Z that makes the BVH's rest facing the
// target's (hips, else shoulders), recorded in summary->facing_correction_deg.
RestPoses ComputeRestPoses(const BvhMotion& bvh, const Skeleton& target, const RoleMapping& mapping,
                           const RetargetOptions& options, RetargetSummary* summary) {
  RestPoses rest;
  // axes_from_bvh: file axes -> sfsat (before the facing turn).
  const Eigen::Matrix3d axes_from_bvh = options.bvh_y_up
                                            ? Eigen::Matrix3d(BvhYUpFromSfsatZUp().transpose())
                                            : Eigen::Matrix3d::Identity();
  rest.bvh_rest = BvhWorldFromJoint(bvh, options.rest_frame);
  const std::vector<Rigid3d> target_rest = target.WorldFromJointRest();
  const int num_bvh = static_cast<int>(bvh.joints.size());
  const int num_target = target.num_joints();
  rest.target_rest_pos.resize(num_target);
  for (int i = 0; i < num_target; ++i) rest.target_rest_pos[i] = target_rest[i].translation;

  Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
  if (options.align_facing) {
    for (const auto& [l, r] : {std::pair<std::string, std::string>{"left_hip", "right_hip"},
                               {"left_shoulder", "right_shoulder"}}) {
      const MappedRole* ml = mapping.Find(l);
      const MappedRole* mr = mapping.Find(r);
      if (!ml || !mr) continue;
      const Eigen::Vector3d fb = Facing(axes_from_bvh * rest.bvh_rest[ml->bvh].translation,
                                        axes_from_bvh * rest.bvh_rest[mr->bvh].translation);
      const Eigen::Vector3d ft =
          Facing(rest.target_rest_pos[ml->target], rest.target_rest_pos[mr->target]);
      if (fb.norm() < kMinBoneLength || ft.norm() < kMinBoneLength) continue;
      const double angle =
          std::atan2(fb.x() * ft.y() - fb.y() * ft.x(), fb.x() * ft.x() + fb.y() * ft.y());
      turn = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      summary->facing_correction_deg = RadToDeg(angle);
      break;
    }
  }
  rest.m = turn * axes_from_bvh;
  rest.bvh_rest_pos.resize(num_bvh);
  for (int i = 0; i < num_bvh; ++i) rest.bvh_rest_pos[i] = rest.m * rest.bvh_rest[i].translation;
  return rest;
}

bool IsAnkle(const std::string& role) { return role == "left_ankle" || role == "right_ankle"; }

// Rest correction K(r) per mapped role (step 2 of the header comment), parents
// first. The bone runs to the nearest canonical descendant role that has some
// length on both sides (the CMU pelvis -> spine has none: lowerback sits on
// Hips, so pelvis -> chest is used). Roles without such a bone (head, wrists,
// toes, zero-length joints) inherit the correction of their nearest mapped
// ancestor, so they stay rigid with it as at rest.
std::vector<Eigen::Quaterniond> RestCorrections(const Skeleton& target, const RoleMapping& mapping,
                                                const RestPoses& rest,
                                                const RetargetOptions& options) {
  const std::vector<MappedRole>& mapped = mapping.mapped;
  const std::vector<int>& mapped_at_target = mapping.mapped_at_target;
  std::vector<Eigen::Quaterniond> correction(mapped.size(), Eigen::Quaterniond::Identity());
  for (int t = 0; t < target.num_joints(); ++t) {
    const int k = mapped_at_target[t];
    if (k < 0) continue;
    const MappedRole& r = mapped[k];
    bool found = false;
    for (auto it = CanonicalChildRole().find(r.role); it != CanonicalChildRole().end();
         it = CanonicalChildRole().find(it->second)) {
      const MappedRole* child = mapping.Find(it->second);
      if (!child) continue;
      const Eigen::Vector3d db = rest.bvh_rest_pos[child->bvh] - rest.bvh_rest_pos[r.bvh];
      const Eigen::Vector3d dt =
          rest.target_rest_pos[child->target] - rest.target_rest_pos[r.target];
      if (db.norm() < kMinBoneLength || dt.norm() < kMinBoneLength) continue;
      if (options.feet_flat_at_rest && IsAnkle(r.role)) {
        // Both rest poses stand on flat feet: the slope of ankle -> toe is
        // anatomy (ankle height, foot length), not pose. Only turn the heading.
        const Eigen::Vector2d hb = db.head<2>(), ht = dt.head<2>();
        if (hb.norm() > kMinBoneLength && ht.norm() > kMinBoneLength) {
          const double angle = std::atan2(ht.x() * hb.y() - ht.y() * hb.x(), ht.dot(hb));
          correction[k] = Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
        }
      } else {
        correction[k] = Eigen::Quaterniond::FromTwoVectors(dt.normalized(), db.normalized());
      }
      found = true;
      break;
    }
    if (found) continue;
    // A foot without a toe bone stays as at rest (flat) rather than taking the
    // shin's correction (CMU shins are slanted 20 deg at rest; feet are flat).
    if (options.feet_flat_at_rest && IsAnkle(r.role)) continue;
    for (int a = target.joint(t).parent; a >= 0; a = target.joint(a).parent) {
      if (mapped_at_target[a] >= 0) {
        correction[k] = correction[mapped_at_target[a]];
        break;
      }
    }
  }
  return correction;
}

// Leg ratio, BVH units (given or inferred from the vertical extents of the
// mapped joints) and the root motion scale (step 3 of the header comment).
Status ComputeScales(const RoleMapping& mapping, const RestPoses& rest,
                     const RetargetOptions& options, RetargetSummary* summary) {
  double bvh_leg = 0.0, target_leg = 0.0;
  int sides = 0;
  for (const char* side : {"left", "right"}) {
    const MappedRole* hip = mapping.Find(std::string(side) + "_hip");
    const MappedRole* knee = mapping.Find(std::string(side) + "_knee");
    const MappedRole* ankle = mapping.Find(std::string(side) + "_ankle");
    if (!hip || !knee || !ankle) continue;
    bvh_leg += (rest.bvh_rest_pos[knee->bvh] - rest.bvh_rest_pos[hip->bvh]).norm() +
               (rest.bvh_rest_pos[ankle->bvh] - rest.bvh_rest_pos[knee->bvh]).norm();
    target_leg += (rest.target_rest_pos[knee->target] - rest.target_rest_pos[hip->target]).norm() +
                  (rest.target_rest_pos[ankle->target] - rest.target_rest_pos[knee->target]).norm();
    ++sides;
  }
  if (sides > 0 && bvh_leg > kMinBoneLength) summary->leg_ratio = target_leg / bvh_leg;
  summary->units_to_m = options.bvh_units_to_m;
  if (summary->units_to_m == 0.0) {
    double bmin = std::numeric_limits<double>::max(), bmax = -bmin, tmin = bmin, tmax = -bmin;
    for (const MappedRole& r : mapping.mapped) {
      bmin = std::min(bmin, rest.bvh_rest_pos[r.bvh].z());
      bmax = std::max(bmax, rest.bvh_rest_pos[r.bvh].z());
      tmin = std::min(tmin, rest.target_rest_pos[r.target].z());
      tmax = std::max(tmax, rest.target_rest_pos[r.target].z());
    }
    if (bmax - bmin > kMinBoneLength && tmax - tmin > kMinBoneLength) {
      summary->units_to_m = (tmax - tmin) / (bmax - bmin);
    } else if (summary->leg_ratio > 0.0) {
      summary->units_to_m = summary->leg_ratio;
    } else {
      return Status::Error(
          "RetargetBvh: cannot infer the BVH units (the mapped joints have no vertical extent); "
          "set bvh_units_to_m");
    }
  }
  summary->root_scale = options.scale_root_by_leg_ratio && summary->leg_ratio > 0.0
                            ? summary->leg_ratio
                            : summary->units_to_m;
  return Status::Ok();
}

// An elbow or knee of the target put onto its hinge axis (hinge_projection.h).
struct HingeLimb {
  std::string role;  // "left_elbow"
  int upper = -1;    // target joint of the proximal role ("left_shoulder")
  int hinge = -1;    // target joint of the hinge role
  int upper_k = -1;  // indices into RoleMapping::mapped
  int hinge_k = -1;
  Eigen::Vector3d u0, f0, axis;  // rest world: upper bone, lower bone, hinge axis
  int flexion_sign = 0;          // +1 elbows, -1 knees (as scripts flex them)
};

// The hinges whose proximal, hinge and distal roles are all mapped and have bones.
std::vector<HingeLimb> FindHingeLimbs(const Skeleton& target, const RoleMapping& mapping,
                                      const RestPoses& rest) {
  std::vector<HingeLimb> limbs;
  for (const MappedRole& r : mapping.mapped) {
    if (!IsHingeRole(r.role)) continue;
    const MappedRole* upper = mapping.Find(HingeProximalRole(r.role));
    const int distal = target.FindRole(HingeDistalRole(r.role));
    if (!upper || distal < 0) continue;
    HingeLimb limb;
    limb.role = r.role;
    limb.upper = upper->target;
    limb.hinge = r.target;
    limb.upper_k = mapping.role_index.at(upper->role);
    limb.hinge_k = mapping.role_index.at(r.role);
    limb.u0 = rest.target_rest_pos[r.target] - rest.target_rest_pos[upper->target];
    limb.f0 = rest.target_rest_pos[distal] - rest.target_rest_pos[r.target];
    if (limb.u0.norm() < kMinBoneLength || limb.f0.norm() < kMinBoneLength) continue;
    limb.u0.normalize();
    limb.f0.normalize();
    limb.axis = RestHingeAxis(target, r.target);
    limb.flexion_sign = r.role.find("elbow") != std::string::npos ? 1 : -1;
    if (std::abs(limb.axis.dot(limb.u0)) > 1.0 - 1e-9) continue;
    limbs.push_back(limb);
  }
  return limbs;
}

// What one hinge lost in one source frame (degrees).
struct HingeLoss {
  double residual_deg = 0.0;
  double upper_twist_deg = 0.0;
  double direction_error_deg = 0.0;
};

// One source frame -> target pose, with the root translation before
// placement (steps 2 and 3 of the header comment), and the hinge projection.
class FrameRetargeter {
 public:
  FrameRetargeter(const BvhMotion& bvh, const Skeleton& target, const RoleMapping& mapping,
                  const RestPoses& rest, const std::vector<Eigen::Quaterniond>& correction,
                  const std::vector<HingeLimb>& hinges, double root_scale)
      : bvh_(bvh),
        target_(target),
        mapping_(mapping),
        rest_(rest),
        correction_(correction),
        hinges_(hinges),
        root_scale_(root_scale),
        pelvis_(mapping.Find("pelvis")) {}

  // The pose of source frame f; `loss`, when given, gets one entry per hinge.
  SkeletonPose operator()(int f, std::vector<HingeLoss>* loss = nullptr) const {
    const Eigen::Matrix3d& m = rest_.m;
    const int num_target = target_.num_joints();
    const std::vector<Rigid3d> world = BvhWorldFromJoint(bvh_, f);
    // World rotation change since rest of every mapped target joint.
    std::vector<Eigen::Quaterniond> change(num_target, Eigen::Quaterniond::Identity());
    for (int i = 0; i < num_target; ++i) {
      const int k = mapping_.mapped_at_target[i];
      if (k < 0) continue;
      const int b = mapping_.mapped[k].bvh;
      const Eigen::Matrix3d d_bvh = m * world[b].RotationMatrix() *
                                    rest_.bvh_rest[b].RotationMatrix().transpose() * m.transpose();
      change[i] = (Eigen::Quaterniond(d_bvh) * correction_[k]).normalized();
    }
    if (loss) loss->clear();
    for (const HingeLimb& h : hinges_) {
      const HingeProjection p =
          ProjectOntoHinge(change[h.upper], change[h.hinge], h.u0, h.f0, h.axis);
      change[h.upper] = p.upper;
      change[h.hinge] = p.lower;
      if (loss) {
        loss->push_back({RadToDeg(p.residual_rad), RadToDeg(std::abs(p.upper_twist_rad)),
                         RadToDeg(p.direction_error_rad)});
      }
    }
    // Unmapped joints move with their parent; local rotations from the changes.
    std::map<int, Eigen::Quaterniond> deltas;
    for (int i = 0; i < num_target; ++i) {
      const int p = target_.joint(i).parent;
      if (mapping_.mapped_at_target[i] < 0) {
        change[i] = p >= 0 ? change[p] : Eigen::Quaterniond::Identity();
      }
      deltas[i] = p >= 0 ? (change[p].conjugate() * change[i]).normalized() : change[i];
    }
    SkeletonPose pose = PoseFromRoleRotations(target_, deltas, Eigen::Vector3d::Zero());
    const Eigen::Vector3d pelvis_now = target_.WorldFromJoint(pose)[pelvis_->target].translation;
    const Eigen::Vector3d wanted = root_scale_ * (m * world[pelvis_->bvh].translation);
    pose.root_translation = wanted - pelvis_now;
    return pose;
  }

 private:
  const BvhMotion& bvh_;
  const Skeleton& target_;
  const RoleMapping& mapping_;
  const RestPoses& rest_;
  const std::vector<Eigen::Quaterniond>& correction_;
  const std::vector<HingeLimb>& hinges_;
  double root_scale_;
  const MappedRole* pelvis_;
};

// The output frames (options.first_frame, num_frames, target_fps): source
// frames as they are, or slerped between the two nearest when resampling.
// Sets summary->fps.
// `losses` gets the hinge losses of every source frame that is retargeted.
StatusOr<std::vector<SkeletonPose>> OutputFrames(const BvhMotion& bvh,
                                                 const FrameRetargeter& frame_retargeter,
                                                 int num_target, const RetargetOptions& options,
                                                 RetargetSummary* summary,
                                                 std::vector<std::vector<HingeLoss>>* losses) {
  auto retarget_frame = [&](int f) {
    std::vector<HingeLoss> loss;
    SkeletonPose pose = frame_retargeter(f, &loss);
    losses->push_back(std::move(loss));
    return pose;
  };
  const double src_fps = 1.0 / bvh.frame_time_s;
  const int src_count = bvh.num_frames() - options.first_frame;
  const bool resample =
      options.target_fps > 0.0 && std::abs(options.target_fps - src_fps) > 1e-4 * src_fps;
  summary->fps = options.target_fps > 0.0 ? options.target_fps : src_fps;
  int available = src_count;
  if (resample) {
    available = static_cast<int>(std::floor((src_count - 1) / src_fps * summary->fps + 1e-6)) + 1;
  }
  const int count = options.num_frames == -1 ? available : options.num_frames;
  if (count > available) {
    return Status::Error("RetargetBvh: " + std::to_string(count) + " frames asked from frame " +
                         std::to_string(options.first_frame) + ", but the clip holds " +
                         std::to_string(available) + " at " + std::to_string(summary->fps) +
                         " fps");
  }
  std::vector<SkeletonPose> poses;
  poses.reserve(count);
  std::map<int, SkeletonPose> cache;
  auto source_pose = [&](int f) -> const SkeletonPose& {
    auto it = cache.find(f);
    if (it == cache.end()) it = cache.emplace(f, retarget_frame(f)).first;
    return it->second;
  };
  for (int k = 0; k < count; ++k) {
    if (!resample) {
      poses.push_back(retarget_frame(options.first_frame + k));
      continue;
    }
    const double u = k / summary->fps * src_fps;
    int i0 = static_cast<int>(std::floor(u));
    double w = u - i0;
    if (i0 >= src_count - 1) {
      i0 = src_count - 1;
      w = 0.0;
    }
    const SkeletonPose& a = source_pose(options.first_frame + i0);
    if (w < 1e-12) {
      poses.push_back(a);
    } else {
      const SkeletonPose& b = source_pose(options.first_frame + i0 + 1);
      SkeletonPose p = a;
      for (int j = 0; j < num_target; ++j) {
        p.local_rotations[j] = a.local_rotations[j].slerp(w, b.local_rotations[j]).normalized();
      }
      p.root_translation = (1.0 - w) * a.root_translation + w * b.root_translation;
      poses.push_back(std::move(p));
    }
    // Keep the cache small: only frames at or after i0 are needed later.
    while (!cache.empty() && cache.begin()->first < options.first_frame + i0)
      cache.erase(cache.begin());
  }
  return poses;
}

// The vertical correction per output frame from the feet's clearance above
// their rest heights (step 4 of the header comment).
std::vector<double> GroundLift(const std::vector<double>& clearance, const RetargetOptions& options,
                               double fps) {
  const int n = static_cast<int>(clearance.size());
  std::vector<double> lift(n, 0.0);
  const int half = static_cast<int>(std::round(0.5 * options.ground_window_s * fps));
  if (options.ground_window_s == 0.0 || half >= n) {
    std::fill(lift.begin(), lift.end(), -Percentile(clearance, options.ground_percentile));
    return lift;
  }
  // Follow the floor: the lowest foot clearance within +-half frames, then
  // averaged over the same window so the correction has no kinks.
  std::vector<double> floor(n);
  for (int t = 0; t < n; ++t) {
    const int a = std::max(0, t - half), b = std::min(n - 1, t + half);
    floor[t] = *std::min_element(clearance.begin() + a, clearance.begin() + b + 1);
  }
  for (int t = 0; t < n; ++t) {
    const int a = std::max(0, t - half), b = std::min(n - 1, t + half);
    double sum = 0.0;
    for (int k = a; k <= b; ++k) sum += floor[k];
    lift[t] = -sum / (b - a + 1);
  }
  return lift;
}

// Placement: one horizontal shift per clip (options.horizontal_placement) and
// the ground correction per frame, added to the root translations.
void PlaceClip(const Skeleton& target, int pelvis, const RestPoses& rest,
               const RetargetOptions& options, RetargetSummary* summary,
               std::vector<SkeletonPose>* poses) {
  std::vector<int> feet;
  for (const char* role : {"left_ankle", "left_toe", "right_ankle", "right_toe"}) {
    const int j = target.FindRole(role);
    if (j >= 0) feet.push_back(j);
  }
  if (feet.empty()) {
    for (int j = 0; j < target.num_joints(); ++j) feet.push_back(j);
  }
  Eigen::Vector2d xy_min(std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  Eigen::Vector2d xy_max = -xy_min;
  std::vector<double> clearance;
  clearance.reserve(poses->size());
  for (const SkeletonPose& pose : *poses) {
    const std::vector<Rigid3d> world = target.WorldFromJoint(pose);
    const Eigen::Vector2d xy = world[pelvis].translation.head<2>();
    xy_min = xy_min.cwiseMin(xy);
    xy_max = xy_max.cwiseMax(xy);
    double c = std::numeric_limits<double>::max();
    for (int j : feet) c = std::min(c, world[j].translation.z() - rest.target_rest_pos[j].z());
    clearance.push_back(c);
  }
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  const Eigen::Vector2d rest_xy = rest.target_rest_pos[pelvis].head<2>();
  if (!poses->empty()) {
    const std::vector<Rigid3d> first = target.WorldFromJoint(poses->front());
    switch (options.horizontal_placement) {
      case HorizontalPlacement::kCenterOnRest:
        shift.head<2>() = rest_xy - 0.5 * (xy_min + xy_max);
        break;
      case HorizontalPlacement::kStartAtRest:
        shift.head<2>() = rest_xy - first[pelvis].translation.head<2>();
        break;
      case HorizontalPlacement::kKeepBvh:
        break;
    }
  }
  std::vector<double> lift(poses->size(), 0.0);
  if (options.place_on_ground && !poses->empty()) {
    lift = GroundLift(clearance, options, summary->fps);
    const auto [lo, hi] = std::minmax_element(lift.begin(), lift.end());
    summary->ground_offset_m = 0.5 * (*lo + *hi);
    summary->ground_offset_range_m = *hi - *lo;
  }
  for (size_t k = 0; k < poses->size(); ++k) {
    (*poses)[k].root_translation += shift + Eigen::Vector3d(0.0, 0.0, lift[k]);
  }
}

// Per hinge: statistics of its losses over the retargeted source frames.
std::vector<RetargetHingeResidual> SummarizeHingeLosses(
    const std::vector<HingeLimb>& hinges, const std::vector<std::vector<HingeLoss>>& losses) {
  std::vector<RetargetHingeResidual> out;
  for (size_t h = 0; h < hinges.size(); ++h) {
    RetargetHingeResidual r;
    r.role = hinges[h].role;
    double sum_sq = 0.0, twist_sq = 0.0;
    int n = 0;
    for (const std::vector<HingeLoss>& frame : losses) {
      if (h >= frame.size()) continue;
      const HingeLoss& l = frame[h];
      sum_sq += l.residual_deg * l.residual_deg;
      twist_sq += l.upper_twist_deg * l.upper_twist_deg;
      r.residual_max_deg = std::max(r.residual_max_deg, l.residual_deg);
      r.upper_twist_max_deg = std::max(r.upper_twist_max_deg, l.upper_twist_deg);
      r.direction_error_max_deg = std::max(r.direction_error_max_deg, l.direction_error_deg);
      ++n;
    }
    if (n > 0) {
      r.residual_rms_deg = std::sqrt(sum_sq / n);
      r.upper_twist_rms_deg = std::sqrt(twist_sq / n);
    }
    out.push_back(r);
  }
  return out;
}

// Canonical roles the target has that the map leaves out.
std::vector<std::string> UnmappedRoles(const Skeleton& target, const RoleMapping& mapping) {
  std::vector<std::string> out;
  for (const Joint& j : target.joints()) {
    if (!j.role.empty() && !mapping.Find(j.role)) out.push_back(j.role);
  }
  return out;
}

}  // namespace

Status RetargetOptions::Check() const {
  if (role_to_bvh_joint.find("pelvis") == role_to_bvh_joint.end()) {
    return Status::Error("RetargetOptions.role_to_bvh_joint: expected an entry for 'pelvis'");
  }
  for (const auto& [role, name] : role_to_bvh_joint) {
    if (!IsCanonicalRole(role)) {
      return Status::Error("RetargetOptions.role_to_bvh_joint: '" + role +
                           "' is not a canonical role (see core/skeleton/body_model.h)");
    }
    if (name.empty()) {
      return Status::Error("RetargetOptions.role_to_bvh_joint['" + role +
                           "']: expected a BVH joint name, got an empty string");
    }
  }
  if (!std::isfinite(bvh_units_to_m) || bvh_units_to_m < 0.0) {
    return Status::Error("RetargetOptions.bvh_units_to_m: expected >= 0 (0 = infer), got " +
                         std::to_string(bvh_units_to_m));
  }
  if (!(ground_window_s >= 0.0) || !std::isfinite(ground_window_s)) {
    return Status::Error("RetargetOptions.ground_window_s: expected >= 0 (0 = one offset), got " +
                         std::to_string(ground_window_s));
  }
  if (!(ground_percentile >= 0.0 && ground_percentile <= 50.0)) {
    return Status::Error("RetargetOptions.ground_percentile: expected 0..50, got " +
                         std::to_string(ground_percentile));
  }
  if (first_frame < 0) {
    return Status::Error("RetargetOptions.first_frame: expected >= 0, got " +
                         std::to_string(first_frame));
  }
  if (rest_frame < -1) {
    return Status::Error(
        "RetargetOptions.rest_frame: expected -1 (the zero pose) or a frame >= 0, "
        "got " +
        std::to_string(rest_frame));
  }
  if (num_frames != -1 && num_frames < 1) {
    return Status::Error("RetargetOptions.num_frames: expected -1 (all) or >= 1, got " +
                         std::to_string(num_frames));
  }
  if (!std::isfinite(target_fps) || target_fps < 0.0) {
    return Status::Error("RetargetOptions.target_fps: expected >= 0 (0 = keep), got " +
                         std::to_string(target_fps));
  }
  return Status::Ok();
}

StatusOr<std::vector<SkeletonPose>> RetargetBvh(const BvhMotion& bvh, const Skeleton& target,
                                                const RetargetOptions& options,
                                                RetargetSummary* summary_out) {
  SFSAT_RETURN_IF_ERROR(options.Check());
  if (target.num_joints() == 0) return Status::Error("RetargetBvh: the target has no joints");
  if (bvh.joints.empty() || bvh.num_frames() == 0) {
    return Status::Error("RetargetBvh: the BVH has no joints or no frames");
  }
  if (options.rest_frame >= bvh.num_frames()) {
    return Status::Error("RetargetBvh: rest_pose: frame " + std::to_string(options.rest_frame) +
                         " is past the clip's " + std::to_string(bvh.num_frames()) + " frames");
  }
  if (options.first_frame >= bvh.num_frames()) {
    return Status::Error("RetargetBvh: first_frame " + std::to_string(options.first_frame) +
                         " is past the clip's " + std::to_string(bvh.num_frames()) + " frames");
  }
  RetargetSummary summary;
  SFSAT_ASSIGN_OR_RETURN(const RoleMapping mapping,
                         ResolveRoleMapping(bvh, target, options, &summary.ignored_roles));
  const RestPoses rest = ComputeRestPoses(bvh, target, mapping, options, &summary);
  const std::vector<Eigen::Quaterniond> correction =
      RestCorrections(target, mapping, rest, options);
  SFSAT_RETURN_IF_ERROR(ComputeScales(mapping, rest, options, &summary));
  const std::vector<HingeLimb> hinges =
      options.project_hinges ? FindHingeLimbs(target, mapping, rest) : std::vector<HingeLimb>{};
  const FrameRetargeter retarget_frame(bvh, target, mapping, rest, correction, hinges,
                                       summary.root_scale);
  std::vector<std::vector<HingeLoss>> losses;
  SFSAT_ASSIGN_OR_RETURN(
      std::vector<SkeletonPose> poses,
      OutputFrames(bvh, retarget_frame, target.num_joints(), options, &summary, &losses));
  summary.hinges = SummarizeHingeLosses(hinges, losses);
  summary.unmapped_roles = UnmappedRoles(target, mapping);
  summary.rest_frame = options.rest_frame;
  PlaceClip(target, mapping.Find("pelvis")->target, rest, options, &summary, &poses);
  summary.num_frames = static_cast<int>(poses.size());
  if (summary_out) *summary_out = summary;
  return poses;
}

}  // namespace sfsat
