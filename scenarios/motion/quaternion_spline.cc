#include "scenarios/motion/quaternion_spline.h"

#include <cmath>
#include <string>

#include "core/geometry/rotation.h"

namespace sfsat {

const char* EaseName(Ease ease) {
  switch (ease) {
    case Ease::kSmooth:
      return "smooth";
    case Ease::kInOut:
      return "in_out";
    case Ease::kIn:
      return "in";
    case Ease::kOut:
      return "out";
    case Ease::kLinear:
      return "linear";
  }
  return "smooth";
}

bool ParseEase(const std::string& name, Ease* ease) {
  for (Ease e : {Ease::kSmooth, Ease::kInOut, Ease::kIn, Ease::kOut, Ease::kLinear}) {
    if (name == EaseName(e)) {
      *ease = e;
      return true;
    }
  }
  return false;
}

double EaseTiming(Ease ease, double u) {
  switch (ease) {
    case Ease::kLinear:
      return u;
    case Ease::kIn:
      return u * u;
    case Ease::kOut:
      return 1.0 - (1.0 - u) * (1.0 - u);
    case Ease::kInOut:
    case Ease::kSmooth:
      return u * u * (3.0 - 2.0 * u);
  }
  return u;
}

Eigen::Vector3d WorldRotationVector(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return AngleAxisFromQuaternion(b * a.conjugate());  // angle in [0, pi]: shortest arc
}

Eigen::Quaterniond SlerpShortest(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                 double u) {
  if (u == 0.0) return a;
  if (u == 1.0) return b;
  // a * exp(u log(a^-1 b)), written with the world-frame rotation vector.
  return (QuaternionFromAngleAxis(u * WorldRotationVector(a, b)) * a).normalized();
}

Eigen::Vector3d CatmullRomAngularVelocity(const Eigen::Quaterniond& q0,
                                          const Eigen::Quaterniond& q1,
                                          const Eigen::Quaterniond& q2, double t0, double t2) {
  // Sum of the two short arcs rather than log(q2 q0^-1), which would wrap when the
  // two neighbours are more than 180 degrees apart.
  return (WorldRotationVector(q0, q1) + WorldRotationVector(q1, q2)) / (t2 - t0);
}

Eigen::Vector3d CatmullRomVelocity(const Eigen::Vector3d& p0, const Eigen::Vector3d& p2, double t0,
                                   double t2) {
  return (p2 - p0) / (t2 - t0);
}

Eigen::Quaterniond HermiteSlerp(const Eigen::Quaterniond& q0, const Eigen::Vector3d& w0,
                                const Eigen::Quaterniond& q1, const Eigen::Vector3d& w1,
                                double duration_s, double u) {
  if (u == 0.0) return q0;
  if (u == 1.0) return q1;
  // Bezier control points one third of the segment along the end tangents.
  const Eigen::Quaterniond b0 = q0;
  const Eigen::Quaterniond b1 = QuaternionFromAngleAxis(w0 * (duration_s / 3.0)) * q0;
  const Eigen::Quaterniond b2 = QuaternionFromAngleAxis(-w1 * (duration_s / 3.0)) * q1;
  const Eigen::Quaterniond b3 = q1;
  const Eigen::Quaterniond c0 = SlerpShortest(b0, b1, u);
  const Eigen::Quaterniond c1 = SlerpShortest(b1, b2, u);
  const Eigen::Quaterniond c2 = SlerpShortest(b2, b3, u);
  const Eigen::Quaterniond d0 = SlerpShortest(c0, c1, u);
  const Eigen::Quaterniond d1 = SlerpShortest(c1, c2, u);
  return SlerpShortest(d0, d1, u);
}

Eigen::Vector3d HermiteLerp(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                            const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double duration_s,
                            double u) {
  if (u == 0.0) return p0;
  if (u == 1.0) return p1;
  const Eigen::Vector3d b1 = p0 + v0 * (duration_s / 3.0);
  const Eigen::Vector3d b2 = p1 - v1 * (duration_s / 3.0);
  const double s = 1.0 - u;
  return s * s * s * p0 + 3.0 * s * s * u * b1 + 3.0 * s * u * u * b2 + u * u * u * p1;
}

}  // namespace sfsat
