// The OpenGL clip-space projection that reproduces sfsat's OpenCV pinhole model
// (core/camera/camera.h) exactly.
//
// Conventions:
//  - Input points are in the camera frame (x right, y down, z forward, metres).
//  - Pixel (u, v) = OpenCV pixel whose centre is at u = fx X/Z + cx,
//    v = fy Y/Z + cy (origin top-left, y down, centres at integer coordinates).
//  - GL window coordinates put pixel centres at (i + 0.5, j + 0.5). The matrix
//    maps OpenCV (u, v) to GL window (u + 0.5, v + 0.5): GL's raster row j is
//    OpenCV row j, so glReadPixels (which returns row 0 first) yields images in
//    OpenCV row order with no flip. The y axis is mirrored relative to GL's usual
//    convention, so triangles counter-clockwise seen from outside appear
//    clockwise in window space (only matters for face culling).
//  - Depth: NDC z = -1 at Z = near_m, +1 at Z = far_m (GL_LESS depth test); clip
//    w = Z, so gl_FragCoord.w = 1 / Z at every pixel centre.
//  - Distortion is not modelled here (a pinhole matrix cannot); callers reject
//    distorted intrinsics or warp afterwards.
#pragma once

#include <Eigen/Core>

#include "core/camera/camera.h"

namespace sfsat {

// clip_from_camera for intrinsics (fx, fy, cx, cy, width, height); needs
// 0 < near_m < far_m.
Eigen::Matrix4d GlClipFromCamera(const CameraIntrinsics& intrinsics, double near_m, double far_m);

}  // namespace sfsat
