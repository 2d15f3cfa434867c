// A rigid, textured analytic object on a turntable: the scenes of
// tests/testing/sfs_test_scene.h ray cast exactly, the object turned by a known
// motion per frame.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include "core/geometry/rigid3.h"
#include "tests/testing/sfs_test_scene.h"

namespace sfsat::testing {

// A box and a sphere beside it: asymmetric, so every turn shows.
inline Scene TurntableObject() {
  return Scene{{{Eigen::Vector3d(0.16, 0.05, 1.18), 0.12}},
               {{Eigen::Vector3d(-0.03, 0.0, 0.95), Eigen::Vector3d(0.14, 0.1, 0.3), 0.2}}};
}

// frame_from_reference of frame j: a turn by j * step about the vertical axis
// through axis_xy (world metres).
inline Rigid3d TurntableMotion(int j, double step_deg, const Eigen::Vector2d& axis_xy) {
  const Eigen::Vector3d axis(axis_xy.x(), axis_xy.y(), 0.0);
  const Eigen::Quaterniond q(
      Eigen::AngleAxisd(j * step_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  return Rigid3d(q, axis - q * axis);
}

}  // namespace sfsat::testing
