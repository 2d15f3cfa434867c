#include "core/camera/rig.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/geometry/rotation.h"

namespace sfsat {

int CameraRig::FindCamera(const std::string& name) const {
  for (int i = 0; i < size(); ++i) {
    if (cameras[i].name == name) return i;
  }
  return -1;
}

Status RingRigOptions::Check() const {
  if (num_cameras < 0) return Status::Error("rig: num_cameras must be >= 0");
  if (num_overhead_cameras < 0) return Status::Error("rig: num_overhead_cameras must be >= 0");
  if (num_cameras + num_overhead_cameras < 1) {
    return Status::Error("rig: num_cameras + num_overhead_cameras must be >= 1");
  }
  if (num_cameras > kMaxRigCameras - num_overhead_cameras) {
    return Status::Error("rig: num_cameras + num_overhead_cameras must be at most " +
                         std::to_string(kMaxRigCameras) + ", got " +
                         std::to_string(int64_t{num_cameras} + num_overhead_cameras));
  }
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    return Status::Error("rig: radius_m must be a positive number of metres");
  }
  if (!std::isfinite(height_m)) return Status::Error("rig: height_m must be finite");
  if (!target_in_world.allFinite()) return Status::Error("rig: target_in_world must be finite");
  if (!std::isfinite(start_angle_deg)) return Status::Error("rig: start_angle_deg must be finite");
  if (width < 1 || width > 16384) return Status::Error("rig: width must be in [1, 16384] pixels");
  if (height < 1 || height > 16384) {
    return Status::Error("rig: height must be in [1, 16384] pixels");
  }
  if (!(horizontal_fov_deg > 1.0 && horizontal_fov_deg < 179.0)) {
    return Status::Error("rig: horizontal_fov_deg must be in (1, 179) degrees");
  }
  if (num_overhead_cameras > 0) {
    if (!std::isfinite(overhead_height_m) || !(overhead_height_m > target_in_world.z())) {
      return Status::Error("rig: overhead_height_m must be above the target's height");
    }
    if (!(overhead_radius_m >= 0.0) || !std::isfinite(overhead_radius_m)) {
      return Status::Error("rig: overhead_radius_m must be >= 0 metres");
    }
  }
  // A camera whose centre coincides with the target cannot look at it.
  const Eigen::Vector2d target_xy = target_in_world.head<2>();
  if (num_cameras > 0 && std::abs(height_m - target_in_world.z()) < 1e-9 &&
      std::abs(target_xy.norm() - radius_m) < 1e-9) {
    return Status::Error("rig: a ring camera would sit on target_in_world");
  }
  return Status::Ok();
}

Rigid3d LookAt(const Eigen::Vector3d& centre_in_world, const Eigen::Vector3d& target_in_world,
               const Eigen::Vector3d& up_in_world) {
  const Eigen::Vector3d forward = (target_in_world - centre_in_world).normalized();
  // Image "down" (+y) is world "down" (-up) made orthogonal to the optical axis.
  Eigen::Vector3d up = up_in_world.normalized();
  Eigen::Vector3d down = -(up - up.dot(forward) * forward);
  if (down.norm() < 1e-9) {
    // Looking straight along up: pick any perpendicular so the result stays a rotation.
    up = std::abs(forward.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
    down = -(up - up.dot(forward) * forward);
  }
  down.normalize();
  const Eigen::Vector3d right = down.cross(forward);  // x = y cross z
  Eigen::Matrix3d world_from_cam_rotation;
  world_from_cam_rotation.col(0) = right;
  world_from_cam_rotation.col(1) = down;
  world_from_cam_rotation.col(2) = forward;
  const Rigid3d world_from_cam(Eigen::Quaterniond(world_from_cam_rotation).normalized(),
                               centre_in_world);
  return world_from_cam.Inverse();
}

namespace {

std::string IndexedName(const char* prefix, int i) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%s%02d", prefix, i);
  return buffer;
}

// Point on a horizontal circle at azimuth measured from +Y counter-clockwise seen from
// above (towards -X).
Eigen::Vector3d RingPoint(double radius_m, double azimuth_rad, double height_m) {
  return Eigen::Vector3d(-radius_m * std::sin(azimuth_rad), radius_m * std::cos(azimuth_rad),
                         height_m);
}

}  // namespace

CameraRig MakeRingRig(const RingRigOptions& options) {
  CameraIntrinsics intrinsics;
  intrinsics.width = options.width;
  intrinsics.height = options.height;
  const double half_fov = DegToRad(options.horizontal_fov_deg) * 0.5;
  intrinsics.fx = 0.5 * options.width / std::tan(half_fov);
  intrinsics.fy = intrinsics.fx;
  // Pixel centres at integer coordinates: the image centre is ((w - 1) / 2, (h - 1) / 2).
  intrinsics.cx = 0.5 * (options.width - 1);
  intrinsics.cy = 0.5 * (options.height - 1);

  CameraRig rig;
  const double start = DegToRad(options.start_angle_deg);
  // `count` cameras named <prefix>NN evenly around a ring, all looking at the target.
  const auto add_ring = [&](const char* prefix, int count, double radius_m, double height_m) {
    for (int i = 0; i < count; ++i) {
      const double azimuth = start + 2.0 * kPi * i / count;
      Camera camera;
      camera.name = IndexedName(prefix, i);
      camera.intrinsics = intrinsics;
      camera.cam_from_world =
          LookAt(RingPoint(radius_m, azimuth, height_m), options.target_in_world);
      rig.cameras.push_back(camera);
    }
  };
  add_ring("cam", options.num_cameras, options.radius_m, options.height_m);
  add_ring("top", options.num_overhead_cameras, options.overhead_radius_m,
           options.overhead_height_m);
  return rig;
}

}  // namespace sfsat
