#include "renderer/render/gl_projection.h"

namespace sfsat {

// With w_clip = Z and window x = (x_ndc + 1) W / 2, asking for
// window x = fx X/Z + cx + 0.5 gives x_clip = (2 fx / W) X + (2 (cx + 0.5) / W - 1) Z;
// likewise for y with H (no sign flip: GL row j is OpenCV row j).
Eigen::Matrix4d GlClipFromCamera(const CameraIntrinsics& c, double near_m, double far_m) {
  const double w = c.width, h = c.height;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2.0 * c.fx / w;
  m(0, 2) = 2.0 * (c.cx + 0.5) / w - 1.0;
  m(1, 1) = 2.0 * c.fy / h;
  m(1, 2) = 2.0 * (c.cy + 0.5) / h - 1.0;
  m(2, 2) = (far_m + near_m) / (far_m - near_m);
  m(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  m(3, 2) = 1.0;
  return m;
}

}  // namespace sfsat
