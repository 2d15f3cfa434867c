// Swing-twist decomposition of a rotation about a given axis.
//
// Any unit quaternion q factors as q = swing * twist, where twist rotates about the
// unit axis a and swing rotates about an axis perpendicular to a. With q = (w, v),
// twist = normalise(w, (v . a) a). The twist angle is what a hinge about a can
// express of q; metrics uses it to compare a hinge's angle with a true joint
// rotation that also has some swing (Cheung et al. Part II, elbows and knees 1 DOF).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace sfsat {

// An angle wrapped to (-pi, pi].
inline double WrapAngleRad(double angle_rad) {
  constexpr double kTwoPi = 6.283185307179586476925;
  double a = std::fmod(angle_rad, kTwoPi);
  if (a <= -kTwoPi / 2) a += kTwoPi;
  if (a > kTwoPi / 2) a -= kTwoPi;
  return a;
}

// The signed twist angle of q about unit_axis (right-handed), in (-pi, pi]. For a
// rotation by theta about unit_axis itself this is theta (wrapped); for a pure
// swing it is 0. Undefined (returns 0) when q is a half-turn about an axis
// perpendicular to unit_axis (w = v . a = 0).
inline double TwistAngleRad(const Eigen::Quaterniond& q, const Eigen::Vector3d& unit_axis) {
  const double projection = q.vec().dot(unit_axis);
  if (projection == 0.0 && q.w() == 0.0) return 0.0;
  return WrapAngleRad(2.0 * std::atan2(projection, q.w()));
}

// The angle of the swing of q about unit_axis (q = swing * twist), in [0, pi]: how far
// q turns unit_axis away from itself, the part of q a hinge about unit_axis cannot
// express. With q = (w, v) and p = v . a the swing is (sqrt(w^2 + p^2), v - p a)
// up to the twist's sign, so its angle is 2 atan2(|v - p a|, sqrt(w^2 + p^2)).
inline double SwingAngleRad(const Eigen::Quaterniond& q, const Eigen::Vector3d& unit_axis) {
  const double projection = q.vec().dot(unit_axis);
  const double off_axis = (q.vec() - projection * unit_axis).norm();
  return 2.0 * std::atan2(off_axis, std::sqrt(q.w() * q.w() + projection * projection));
}

// The twist of q about unit_axis as a quaternion (identity when undefined).
inline Eigen::Quaterniond TwistAbout(const Eigen::Quaterniond& q,
                                     const Eigen::Vector3d& unit_axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(TwistAngleRad(q, unit_axis), unit_axis));
}

}  // namespace sfsat
