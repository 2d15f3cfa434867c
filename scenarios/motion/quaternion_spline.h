// Smooth interpolation of rotations and positions between keyframes.
//
// Every segment between two keys is a cubic Bezier curve, evaluated by de Casteljau
// with slerp for rotations (Shoemake 1985) and with lerp for positions. The inner
// control points come from the tangents (angular / linear velocities) at the two
// keys, so:
//  - zero tangents give the classic ease-in-out (smoothstep 3u^2 - 2u^3 timing),
//  - Catmull-Rom tangents give a C1 curve through the keys (velocity continuous),
//  - the curve passes exactly through both keys at u = 0 and u = 1.
// Angular velocities are world-frame (left-multiplied): q(t + dt) ~ exp(w dt) q(t),
// rad/s as angle-axis vectors. Quaternions are unit Eigen quaternions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace sfsat {

// Timing of one segment (how the motion arrives at a key from the previous one).
enum class Ease {
  kSmooth,  // cubic through the neighbouring keys (Catmull-Rom velocities); default
  kInOut,   // stops at both keys (smoothstep)
  kIn,      // starts slowly, arrives at full speed (u^2)
  kOut,     // starts at full speed, arrives slowly (1 - (1 - u)^2)
  kLinear,  // constant speed (plain slerp / lerp)
};
const char* EaseName(Ease ease);
// Parses "smooth", "in_out", "in", "out", "linear"; false when unknown.
bool ParseEase(const std::string& name, Ease* ease);

// Applies the timing function of a non-smooth ease to u in [0, 1].
double EaseTiming(Ease ease, double u);

// Shortest-arc slerp that also extrapolates (u outside [0, 1]).
Eigen::Quaterniond SlerpShortest(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                 double u);

// Rotation vector (angle-axis, radians) of b * a^-1, shortest arc.
Eigen::Vector3d WorldRotationVector(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// Catmull-Rom velocity at key 1 of three keys at times t0 < t1 < t2.
Eigen::Vector3d CatmullRomAngularVelocity(const Eigen::Quaterniond& q0,
                                          const Eigen::Quaterniond& q1,
                                          const Eigen::Quaterniond& q2, double t0, double t2);
Eigen::Vector3d CatmullRomVelocity(const Eigen::Vector3d& p0, const Eigen::Vector3d& p2, double t0,
                                   double t2);

// Cubic Bezier rotation between q0 (u = 0) and q1 (u = 1) over a segment of
// duration_s, with world-frame angular velocities w0, w1 (rad/s) at its ends.
Eigen::Quaterniond HermiteSlerp(const Eigen::Quaterniond& q0, const Eigen::Vector3d& w0,
                                const Eigen::Quaterniond& q1, const Eigen::Vector3d& w1,
                                double duration_s, double u);
Eigen::Vector3d HermiteLerp(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                            const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double duration_s,
                            double u);

}  // namespace sfsat
