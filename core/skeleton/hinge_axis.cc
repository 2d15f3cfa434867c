#include "core/skeleton/hinge_axis.h"

#include <cmath>
#include <map>

namespace sfsat {
namespace {

struct HingeRoles {
  const char* proximal;
  const char* distal;
};

const std::map<std::string, HingeRoles>& HingeTable() {
  static const std::map<std::string, HingeRoles> kTable = {
      {"left_elbow", {"left_shoulder", "left_wrist"}},
      {"right_elbow", {"right_shoulder", "right_wrist"}},
      {"left_knee", {"left_hip", "left_ankle"}},
      {"right_knee", {"right_hip", "right_ankle"}},
  };
  return kTable;
}

// World x is the hinge axis while the limb is at least this far from it.
constexpr double kMinAngleToLimbDeg = 45.0;

}  // namespace

bool IsHingeRole(const std::string& role) { return HingeTable().count(role) > 0; }

std::string HingeDistalRole(const std::string& role) {
  const auto it = HingeTable().find(role);
  return it == HingeTable().end() ? "" : it->second.distal;
}

std::string HingeProximalRole(const std::string& role) {
  const auto it = HingeTable().find(role);
  return it == HingeTable().end() ? "" : it->second.proximal;
}

Eigen::Vector3d RestHingeAxis(const Skeleton& skeleton, int joint) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const std::string& role = skeleton.joint(joint).role;
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();
  Eigen::Vector3d limb = Eigen::Vector3d::Zero();
  if (const int distal = skeleton.FindRole(HingeDistalRole(role)); distal >= 0) {
    limb = rest[distal].translation - rest[joint].translation;
  }
  if (limb.norm() < 1e-9) {
    if (const int proximal = skeleton.FindRole(HingeProximalRole(role)); proximal >= 0) {
      limb = rest[joint].translation - rest[proximal].translation;
    }
  }
  if (limb.norm() < 1e-9) return x;
  limb.normalize();
  if (std::abs(limb.dot(x)) <= std::cos(kMinAngleToLimbDeg * M_PI / 180.0)) return x;
  // limb x forward: a hanging limb (-z) would give +x.
  const Eigen::Vector3d axis = limb.cross(Eigen::Vector3d::UnitY());
  if (axis.norm() < 1e-6) return x;  // limb along the facing: x is perpendicular to it
  return axis.normalized();
}

Eigen::Quaterniond RestHingeFrame(const Skeleton& skeleton, int joint) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(),
                                            RestHingeAxis(skeleton, joint));
}

}  // namespace sfsat
