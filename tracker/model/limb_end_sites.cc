#include "tracker/model/limb_end_sites.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <string>

#include "core/skeleton/body_model.h"

namespace sfsat {
namespace {

std::vector<Eigen::Vector3d> PointsOfPart(const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<int>& part_ids, BodyPart part) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < points.size(); ++i) {
    if (part_ids[i] == static_cast<int>(part)) out.push_back(points[i]);
  }
  return out;
}

Eigen::Vector3d Mean(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

// The principal direction of the points, pointing away from `from`.
Eigen::Vector3d PrincipalDirection(const std::vector<Eigen::Vector3d>& points,
                                   const Eigen::Vector3d& from) {
  const Eigen::Vector3d mean = Mean(points);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  Eigen::Vector3d d = eigen.eigenvectors().col(2);
  if (d.dot(mean - from) < 0) d = -d;
  return d;
}

}  // namespace

Status EndSiteOptions::Check() const {
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"wrist_fraction", wrist_fraction},
        {"ankle_height_fraction", ankle_height_fraction},
        {"head_height_fraction", head_height_fraction}}) {
    if (!(value > 0 && value < 1)) {
      return Status::Error(std::string(name) + ": expected a fraction in (0, 1)");
    }
  }
  return Status::Ok();
}

StatusOr<std::vector<ModelEndSite>> EstimateEndSites(const std::vector<Eigen::Vector3d>& points,
                                                     const std::vector<int>& part_ids,
                                                     const SkeletonJoints& joints,
                                                     const BodyAxes& axes,
                                                     const EndSiteOptions& options,
                                                     std::vector<std::string>* warnings) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("end site options"));
  if (points.size() != part_ids.size() || points.empty()) {
    return Status::Error("end sites: expected points with one part id each");
  }
  double sole = std::numeric_limits<double>::infinity();
  double top = -sole;
  for (const Eigen::Vector3d& p : points) {
    sole = std::min(sole, p.dot(axes.up));
    top = std::max(top, p.dot(axes.up));
  }
  const double stature = top - sole;
  std::vector<ModelEndSite> sites;
  const auto add = [&](const char* role, BodyPart part, const Eigen::Vector3d& position) {
    ModelEndSite site;
    site.role = role;
    site.part_id = static_cast<int>(part);
    site.position_in_reference_m = position;
    sites.push_back(site);
  };
  struct Limb {
    const char* role;
    const char* joint;
    BodyPart part;
    bool arm;
  };
  const Limb limbs[4] = {{"left_wrist", "left_elbow", BodyPart::kLeftLowerArm, true},
                         {"right_wrist", "right_elbow", BodyPart::kRightLowerArm, true},
                         {"left_ankle", "left_knee", BodyPart::kLeftShin, false},
                         {"right_ankle", "right_knee", BodyPart::kRightShin, false}};
  for (const Limb& limb : limbs) {
    const auto it = joints.find(limb.joint);
    std::vector<Eigen::Vector3d> part = PointsOfPart(points, part_ids, limb.part);
    if (it == joints.end() || part.size() < 10) {
      warnings->push_back(std::string("no ") + limb.role + " end site: too few points on " +
                          PartTable()[static_cast<int>(limb.part) - 1].name);
      continue;
    }
    const Eigen::Vector3d joint = it->second.centre_m;
    if (limb.arm) {
      const Eigen::Vector3d d = PrincipalDirection(part, joint);
      double extent = 0;
      for (const Eigen::Vector3d& p : part) extent = std::max(extent, (p - joint).dot(d));
      add(limb.role, limb.part, joint + options.wrist_fraction * extent * d);
    } else {
      const double ankle_height = sole + options.ankle_height_fraction * stature;
      // The middle of the leg's cross-section just above the ankle (a ring of
      // surface points around the shin bone), then down the line from the knee
      // through it to the ankle's height.
      std::vector<Eigen::Vector3d> slab;
      for (const Eigen::Vector3d& p : part) {
        const double h = p.dot(axes.up) - ankle_height;
        if (h > 0.02 * stature && h < 0.05 * stature) slab.push_back(p);
      }
      if (slab.size() < 10) {
        warnings->push_back(std::string("no ") + limb.role +
                            " end site: too few shin points above the ankle");
        continue;
      }
      const Eigen::Vector3d d = (Mean(slab) - joint).normalized();
      const double along_up = d.dot(axes.up);
      if (!(along_up < -0.2)) {
        warnings->push_back(std::string("no ") + limb.role +
                            " end site: the shin does not point down from the knee");
        continue;
      }
      const double s = (ankle_height - joint.dot(axes.up)) / along_up;
      add(limb.role, limb.part, joint + s * d);
    }
  }
  // Head: the middle of the trunk's points (torso or trunk segment) in the
  // neck's slab.
  const double head_height = sole + options.head_height_fraction * stature;
  std::vector<Eigen::Vector3d> neck;
  for (size_t i = 0; i < points.size(); ++i) {
    const double h = points[i].dot(axes.up);
    const bool trunk = part_ids[i] == static_cast<int>(BodyPart::kTorso) ||
                       part_ids[i] >= kFirstTrunkSegmentPartId;
    if (trunk && std::abs(h - head_height) < 0.02 * stature) {
      neck.push_back(points[i]);
    }
  }
  if (neck.size() < 10) {
    warnings->push_back("no head end site: too few torso points at the head's height");
  } else {
    const Eigen::Vector3d mid = Mean(neck);
    add("head", BodyPart::kTorso, mid + (head_height - mid.dot(axes.up)) * axes.up);
  }
  return sites;
}

}  // namespace sfsat
