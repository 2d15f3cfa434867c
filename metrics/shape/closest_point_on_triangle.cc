#include "metrics/shape/closest_point_on_triangle.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace sfsat {

Eigen::Vector3d ClosestPointOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, double* t) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  double s = 0.0;
  if (length2 > 0.0) s = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  if (t != nullptr) *t = s;
  return a + s * ab;
}

namespace {

// Zero-area triangle: the closest of the closest points on its three edges.
TrianglePoint ClosestPointOnDegenerateTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  double t_ab, t_bc, t_ca;
  const Eigen::Vector3d q_ab = ClosestPointOnSegment(p, a, b, &t_ab);
  const Eigen::Vector3d q_bc = ClosestPointOnSegment(p, b, c, &t_bc);
  const Eigen::Vector3d q_ca = ClosestPointOnSegment(p, c, a, &t_ca);
  const double d_ab = (p - q_ab).squaredNorm();
  const double d_bc = (p - q_bc).squaredNorm();
  const double d_ca = (p - q_ca).squaredNorm();
  if (d_ab <= d_bc && d_ab <= d_ca) return {q_ab, Eigen::Vector3d(1.0 - t_ab, t_ab, 0.0)};
  if (d_bc <= d_ca) return {q_bc, Eigen::Vector3d(0.0, 1.0 - t_bc, t_bc)};
  return {q_ca, Eigen::Vector3d(t_ca, 0.0, 1.0 - t_ca)};
}

}  // namespace

TrianglePoint ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                     const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  // A triangle whose area is negligible against its edge lengths has no usable
  // face region (the barycentric denominator below vanishes).
  const double area2 = ab.cross(ac).squaredNorm();
  const double scale2 = std::max(ab.squaredNorm(), ac.squaredNorm());
  if (!(area2 > 1e-24 * scale2 * scale2)) return ClosestPointOnDegenerateTriangle(p, a, b, c);

  // Vertex region of a.
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Eigen::Vector3d(1, 0, 0)};

  // Vertex region of b.
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Eigen::Vector3d(0, 1, 0)};

  // Edge region of ab.
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, Eigen::Vector3d(1.0 - v, v, 0.0)};
  }

  // Vertex region of c.
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Eigen::Vector3d(0, 0, 1)};

  // Edge region of ac.
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, Eigen::Vector3d(1.0 - w, 0.0, w)};
  }

  // Edge region of bc.
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), Eigen::Vector3d(0.0, 1.0 - w, w)};
  }

  // Face region: barycentric coordinates from the signed sub-areas.
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom;
  const double w = vc * denom;
  return {a + v * ab + w * ac, Eigen::Vector3d(1.0 - v - w, v, w)};
}

}  // namespace sfsat
