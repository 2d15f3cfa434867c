// Fast bicubic sampling of a prepared camera's distance and color images, with
// derivatives: the same values as the Ceres BiCubicInterpolator views of
// tracker/sfs/camera_frame.h (Catmull-Rom cubic Hermite splines in rows and then
// columns, indices clamped to the image border), equal up to rounding.
//
// Why it is faster: Ceres evaluates the 1D spline 5 times per channel with
// per-value bounds clamping through Grid2D; here the spline weights of the point
// are computed once, the 4x4 neighbourhood's clamped rows and columns once, and
// shared by the distance and the three color channels.
//
// Conventions: pixel (u, v) = (column, row), pixel centres at integer coordinates
// (core/camera/camera.h); derivatives per pixel.
#pragma once

#include <algorithm>
#include <cmath>

#include "tracker/sfs/camera_frame.h"

namespace sfsat {

// Catmull-Rom weights of the four samples at x - 1, x, x + 1, x + 2 for a
// fraction t in [0, 1), and their derivatives with respect to t: the linear form
// of ceres::CubicHermiteSpline.
inline void CatmullRomWeights(double t, double w[4], double dw[4]) {
  const double t2 = t * t;
  const double t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
  w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
  w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
  dw[0] = 0.5 * (-3.0 * t2 + 4.0 * t - 1.0);
  dw[1] = 0.5 * (9.0 * t2 - 10.0 * t);
  dw[2] = 0.5 * (-9.0 * t2 + 8.0 * t + 1.0);
  dw[3] = 0.5 * (3.0 * t2 - 2.0 * t);
}

class BicubicSampler {
 public:
  // camera's distance_px (CV_32FC1) and color_rgb (CV_32FC3) may each be empty;
  // the matching Sample* call must then not be made. The camera must outlive
  // the sampler.
  explicit BicubicSampler(const PreparedCamera& camera)
      : distance_(camera.distance_px.empty() ? nullptr : &camera.distance_px),
        color_(camera.color_rgb.empty() ? nullptr : &camera.color_rgb),
        width_(camera.distance_px.empty() ? camera.color_rgb.cols : camera.distance_px.cols),
        height_(camera.distance_px.empty() ? camera.color_rgb.rows : camera.distance_px.rows) {}

  bool has_distance() const { return distance_ != nullptr; }
  bool has_color() const { return color_ != nullptr; }

  // The spline weights and clamped neighbourhood of one position.
  struct Stencil {
    int rows[4];
    int cols[4];
    double wr[4], dwr[4];  // along v
    double wc[4], dwc[4];  // along u
  };
  Stencil MakeStencil(double u, double v) const {
    // Beyond two pixels outside the image every sample clamps to the border, so
    // the value is the border's and both derivatives vanish (the weights sum to 1,
    // their derivatives to 0) for any fraction: clamping the position first keeps
    // the integer conversion defined without changing the result.
    u = std::clamp(u, -3.0, static_cast<double>(width_) + 2.0);
    v = std::clamp(v, -3.0, static_cast<double>(height_) + 2.0);
    Stencil s;
    const double row = std::floor(v);
    const double col = std::floor(u);
    CatmullRomWeights(v - row, s.wr, s.dwr);
    CatmullRomWeights(u - col, s.wc, s.dwc);
    const int r0 = static_cast<int>(row) - 1;
    const int c0 = static_cast<int>(col) - 1;
    for (int i = 0; i < 4; ++i) {
      s.rows[i] = std::clamp(r0 + i, 0, height_ - 1);
      s.cols[i] = std::clamp(c0 + i, 0, width_ - 1);
    }
    return s;
  }

  // Distance (pixels) and its derivatives along u and v.
  void SampleDistance(const Stencil& s, double* d, double* dd_du, double* dd_dv) const {
    double f = 0, fu = 0, fv = 0;
    for (int i = 0; i < 4; ++i) {
      const float* line = distance_->ptr<float>(s.rows[i]);
      double g = 0, h = 0;
      for (int j = 0; j < 4; ++j) {
        const double p = line[s.cols[j]];
        g += s.wc[j] * p;
        h += s.dwc[j] * p;
      }
      f += s.wr[i] * g;
      fv += s.dwr[i] * g;
      fu += s.wr[i] * h;
    }
    *d = f;
    *dd_du = fu;
    *dd_dv = fv;
  }

  // RGB in [0, 1] and its derivatives along u and v (3 values each).
  void SampleColor(const Stencil& s, double rgb[3], double drgb_du[3], double drgb_dv[3]) const {
    double f[3] = {0, 0, 0}, fu[3] = {0, 0, 0}, fv[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      const float* line = color_->ptr<float>(s.rows[i]);
      double g[3] = {0, 0, 0}, h[3] = {0, 0, 0};
      for (int j = 0; j < 4; ++j) {
        const float* p = line + 3 * s.cols[j];
        for (int ch = 0; ch < 3; ++ch) {
          g[ch] += s.wc[j] * p[ch];
          h[ch] += s.dwc[j] * p[ch];
        }
      }
      for (int ch = 0; ch < 3; ++ch) {
        f[ch] += s.wr[i] * g[ch];
        fv[ch] += s.dwr[i] * g[ch];
        fu[ch] += s.wr[i] * h[ch];
      }
    }
    for (int ch = 0; ch < 3; ++ch) {
      rgb[ch] = f[ch];
      drgb_du[ch] = fu[ch];
      drgb_dv[ch] = fv[ch];
    }
  }

 private:
  const cv::Mat* distance_;
  const cv::Mat* color_;
  int width_;
  int height_;
};

}  // namespace sfsat
