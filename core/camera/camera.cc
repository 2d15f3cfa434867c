#include "core/camera/camera.h"

#include <cmath>
#include <limits>

namespace sfsat {

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& p_in_world) const {
  const Eigen::Vector3d p_in_cam = cam_from_world * p_in_world;
  Eigen::Vector2d uv;
  if (!ProjectPointInCamera(intrinsics, p_in_cam.data(), uv.data())) return std::nullopt;
  return uv;
}

namespace {

// Distorted normalized coordinates of (x, y) and the 2x2 Jacobian d(xd, yd)/d(x, y).
void DistortWithJacobian(const CameraIntrinsics& c, double x, double y, Eigen::Vector2d* xd,
                         Eigen::Matrix2d* jacobian) {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  const double d_radial = c.k1 + r2 * (2.0 * c.k2 + 3.0 * c.k3 * r2);  // d radial / d r2
  (*xd)(0) = x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x);
  (*xd)(1) = y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y;
  (*jacobian)(0, 0) = radial + 2.0 * x * x * d_radial + 2.0 * c.p1 * y + 6.0 * c.p2 * x;
  (*jacobian)(0, 1) = 2.0 * x * y * d_radial + 2.0 * c.p1 * x + 2.0 * c.p2 * y;
  (*jacobian)(1, 0) = 2.0 * x * y * d_radial + 2.0 * c.p1 * x + 2.0 * c.p2 * y;
  (*jacobian)(1, 1) = radial + 2.0 * y * y * d_radial + 6.0 * c.p1 * y + 2.0 * c.p2 * x;
}

}  // namespace

Eigen::Vector2d Camera::PixelToNormalized(const Eigen::Vector2d& pixel) const {
  const CameraIntrinsics& c = intrinsics;
  const Eigen::Vector2d target((pixel.x() - c.cx) / c.fx, (pixel.y() - c.cy) / c.fy);
  if (!c.HasDistortion()) return target;
  // Newton's method on distort(x) = target, started at the distorted point. The
  // Jacobian is analytic; for the mild distortion of real lenses this converges
  // to machine precision in a handful of steps (OpenCV's fixed-point iteration
  // stalls at ~1e-6 for strong k1).
  Eigen::Vector2d x = target;
  Eigen::Vector2d best = x;
  double best_error = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::Vector2d xd;
    Eigen::Matrix2d jacobian;
    DistortWithJacobian(c, x(0), x(1), &xd, &jacobian);
    const Eigen::Vector2d residual = xd - target;
    const double error = residual.norm();
    if (error < best_error) {
      best_error = error;
      best = x;
    }
    if (error < 1e-15) break;
    const double det = jacobian.determinant();
    if (!(std::abs(det) > 1e-12)) break;
    x -= jacobian.inverse() * residual;
    if (!x.allFinite()) break;
  }
  return best;
}

Eigen::Vector3d Camera::PixelRayInWorld(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xy = PixelToNormalized(pixel);
  const Eigen::Vector3d ray_in_cam = Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
  return cam_from_world.rotation.conjugate() * ray_in_cam;
}

}  // namespace sfsat
