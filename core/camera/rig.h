// Camera rigs: the calibrated set of cameras that films a sequence.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/camera/camera.h"
#include "core/util/status.h"

namespace sfsat {

struct CameraRig {
  std::vector<Camera> cameras;

  int size() const { return static_cast<int>(cameras.size()); }
  // Index of the camera with this name, or -1.
  int FindCamera(const std::string& name) const;
};

// N cameras evenly spaced on a horizontal ring, all looking at a target point.
// Camera i sits at azimuth start_angle_deg + i * 360 / N measured from +Y
// counter-clockwise seen from above (so 90 deg is on -X), starting in front of
// the subject, who faces +Y: centre = (-r sin a, r cos a, height_m). The ring is
// centred on the world Z axis. Overhead cameras sit on a smaller ring
// (overhead_radius_m, overhead_height_m) at the same kind of azimuths and also look
// at the target. Intrinsics: fx = fy from the horizontal field of view, principal
// point at the image centre ((width - 1) / 2, (height - 1) / 2), no distortion.
// Names are "cam00", "cam01", ... (overhead: "top00", ...).
// Upper bound on the cameras of a rig (ring and overhead together), checked by
// RingRigOptions::Check before any camera or image is allocated.
inline constexpr int kMaxRigCameras = 256;

struct RingRigOptions {
  int num_cameras = 8;
  double radius_m = 3.5;  // ring radius about the world Z axis
  double height_m = 1.4;  // camera centre height above the ground plane
  Eigen::Vector3d target_in_world = Eigen::Vector3d(0.0, 0.0, 0.95);
  double start_angle_deg = 0.0;      // azimuth of camera 0, from +Y, counter-clockwise
  int width = 640;                   // pixels
  int height = 480;                  // pixels
  double horizontal_fov_deg = 50.0;  // sets fx = fy; principal point at the centre
  int num_overhead_cameras = 0;      // extra cameras above the ring looking down
  double overhead_height_m = 3.5;
  double overhead_radius_m = 1.0;

  Status Check() const;  // names the offending field
};

CameraRig MakeRingRig(const RingRigOptions& options);

// cam_from_world of a camera at centre_in_world looking at target, with image
// "up" (-y) as close as possible to world +Z.
Rigid3d LookAt(const Eigen::Vector3d& centre_in_world, const Eigen::Vector3d& target_in_world,
               const Eigen::Vector3d& up_in_world = Eigen::Vector3d::UnitZ());

}  // namespace sfsat
