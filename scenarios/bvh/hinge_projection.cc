#include "scenarios/bvh/hinge_projection.h"

#include <algorithm>
#include <cmath>

namespace sfsat {
namespace {

// Signed angle turning `from` onto `to` about the unit `axis`, measured in the
// plane perpendicular to it (0 when either projects to nothing).
double SignedAngleAbout(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                        const Eigen::Vector3d& axis) {
  const Eigen::Vector3d p = from - from.dot(axis) * axis;
  const Eigen::Vector3d q = to - to.dot(axis) * axis;
  if (p.norm() < 1e-12 || q.norm() < 1e-12) return 0.0;
  return std::atan2(axis.dot(p.cross(q)), p.dot(q));
}

double AngleBetween(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  return std::atan2(p.cross(q).norm(), p.dot(q));
}

// Bend of the limb (angle between the bones) below which the twist fades out.
constexpr double kFadeStartRad = 15.0 * M_PI / 180.0;
constexpr double kFadeEndRad = 3.0 * M_PI / 180.0;
// A flexion this far against the hinge's sign still counts as none (a straight
// limb's flexion wavers about 0).
constexpr double kHyperextensionToleranceRad = 2.0 * M_PI / 180.0;

}  // namespace

HingeProjection ProjectOntoHinge(const Eigen::Quaterniond& upper, const Eigen::Quaterniond& lower,
                                 const Eigen::Vector3d& u0, const Eigen::Vector3d& f0,
                                 const Eigen::Vector3d& a, int flexion_sign) {
  // The lower bone in the upper segment's rest frame.
  const Eigen::Vector3d g = (upper.conjugate() * (lower * f0)).normalized();
  // Directions v with v.a = a.f0 (reachable by flexion) and v.u0 = u0.g (reachable
  // by twisting the upper segment): v = p a + q u0 + r (a x u0).
  const double c = a.dot(u0);
  const double ca = a.dot(f0), cb = u0.dot(g);
  const double det = 1.0 - c * c;
  const double p = (ca - c * cb) / det;
  const double q = (cb - c * ca) / det;
  const Eigen::Vector3d in_plane = p * a + q * u0;
  const Eigen::Vector3d n = a.cross(u0);
  const double r2 = (1.0 - in_plane.squaredNorm()) / n.squaredNorm();
  const double r = r2 > 0.0 ? std::sqrt(r2) : 0.0;

  HingeProjection best;
  double best_abs_tau = INFINITY;
  bool best_hyperextends = true;
  for (const double sign : {1.0, -1.0}) {
    Eigen::Vector3d v = in_plane + sign * r * n;
    if (v.norm() < 1e-12) continue;
    v.normalize();
    const double tau = SignedAngleAbout(g, v, u0);
    const double phi = SignedAngleAbout(f0, v, a);
    const bool hyperextends = flexion_sign * phi < -kHyperextensionToleranceRad;
    if (hyperextends > best_hyperextends ||
        (hyperextends == best_hyperextends && std::abs(tau) >= best_abs_tau)) {
      continue;
    }
    best_abs_tau = std::abs(tau);
    best_hyperextends = hyperextends;
    best.upper_twist_rad = tau;
    best.flexion_rad = phi;
    best.upper = (upper * Eigen::Quaterniond(Eigen::AngleAxisd(-tau, u0))).normalized();
    best.lower = (best.upper * Eigen::Quaterniond(Eigen::AngleAxisd(phi, a))).normalized();
  }
  if (!std::isfinite(best_abs_tau)) {  // degenerate: keep the upper segment, no flexion
    best.upper = upper;
    best.lower = upper;
  }
  // Near a straight limb the twist that places the axis is ill-conditioned (the
  // cone about u0 shrinks to a point) and would jump between frames: it fades out
  // between kFadeEnd and kFadeStart of bend, and the flexion then follows the bone
  // as closely as the hinge allows (a direction error below the small bend).
  const double bend = AngleBetween(u0, g);
  const double fade_start = kFadeStartRad, fade_end = kFadeEndRad;
  if (std::isfinite(best_abs_tau) && bend < fade_start) {
    const double w = std::clamp((bend - fade_end) / (fade_start - fade_end), 0.0, 1.0);
    const double tau = best.upper_twist_rad * w * w * (3.0 - 2.0 * w);
    best.upper_twist_rad = tau;
    best.upper = (upper * Eigen::Quaterniond(Eigen::AngleAxisd(-tau, u0))).normalized();
    const Eigen::Vector3d g_new = Eigen::AngleAxisd(tau, u0) * g;
    best.flexion_rad = SignedAngleAbout(f0, g_new, a);
    best.lower =
        (best.upper * Eigen::Quaterniond(Eigen::AngleAxisd(best.flexion_rad, a))).normalized();
  }
  best.residual_rad = best.lower.angularDistance(lower);
  best.direction_error_rad = AngleBetween(best.lower * f0, lower * f0);
  return best;
}

}  // namespace sfsat
