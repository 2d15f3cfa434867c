// Analytic scenes for the SFS tests: spheres and boxes seen by a ring of
// cameras, with masks and colors drawn exactly by casting each pixel-centre ray
// (a pixel is foreground when its centre's ray hits the shape).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "core/camera/rig.h"
#include "core/geometry/rigid3.h"
#include "tracker/sfs/silhouette_view.h"

namespace sfsat::testing {

struct Sphere {
  Eigen::Vector3d centre;
  double radius;
};
struct Box {  // oriented box: box_from_world rotation about z, half extents
  Eigen::Vector3d centre;
  Eigen::Vector3d half_extents;
  double yaw_rad = 0;
};

struct Scene {
  std::vector<Sphere> spheres;
  std::vector<Box> boxes;

  // First hit distance along the ray (unit dir), or +inf.
  double Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Sphere& s : spheres) {
      const Eigen::Vector3d oc = o - s.centre;
      const double b = oc.dot(d), c = oc.squaredNorm() - s.radius * s.radius;
      const double disc = b * b - c;
      if (disc < 0) continue;
      const double t = -b - std::sqrt(disc);
      if (t > 0) best = std::min(best, t);
    }
    for (const Box& bx : boxes) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(-bx.yaw_rad, Eigen::Vector3d::UnitZ()).matrix();
      const Eigen::Vector3d ol = r * (o - bx.centre), dl = r * d;
      double lo = 0, hi = std::numeric_limits<double>::infinity();
      bool miss = false;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(dl[a]) < 1e-15) {
          if (std::abs(ol[a]) > bx.half_extents[a]) miss = true;
          continue;
        }
        double t0 = (-bx.half_extents[a] - ol[a]) / dl[a],
               t1 = (bx.half_extents[a] - ol[a]) / dl[a];
        if (t0 > t1) std::swap(t0, t1);
        lo = std::max(lo, t0);
        hi = std::min(hi, t1);
      }
      if (!miss && hi >= lo) best = std::min(best, lo);
    }
    return best;
  }
  // Signed distance (negative inside).
  double Sdf(const Eigen::Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Sphere& s : spheres) best = std::min(best, (p - s.centre).norm() - s.radius);
    for (const Box& bx : boxes) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(-bx.yaw_rad, Eigen::Vector3d::UnitZ()).matrix();
      const Eigen::Vector3d q = (r * (p - bx.centre)).cwiseAbs() - bx.half_extents;
      const double outside = q.cwiseMax(0.0).norm();
      const double inside = std::min(q.maxCoeff(), 0.0);
      best = std::min(best, outside + inside);
    }
    return best;
  }
  // Points on the surface (for containment tests).
  std::vector<Eigen::Vector3d> SurfaceSamples(int per_shape) const {
    std::vector<Eigen::Vector3d> out;
    for (const Sphere& s : spheres) {
      for (int i = 0; i < per_shape; ++i) {  // Fibonacci sphere
        const double z = 1 - 2 * (i + 0.5) / per_shape;
        const double phi = i * M_PI * (3 - std::sqrt(5.0));
        const double rho = std::sqrt(1 - z * z);
        out.push_back(s.centre +
                      s.radius * Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z));
      }
    }
    for (const Box& bx : boxes) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(bx.yaw_rad, Eigen::Vector3d::UnitZ()).matrix();
      uint32_t state = 12345;
      auto rnd = [&state]() {
        state = state * 1664525u + 1013904223u;
        return (state >> 8) / double(1 << 24);
      };
      for (int i = 0; i < per_shape; ++i) {
        const int face = i % 6, axis = face / 2;
        Eigen::Vector3d q(2 * rnd() - 1, 2 * rnd() - 1, 2 * rnd() - 1);
        q[axis] = face % 2 ? 1.0 : -1.0;
        out.push_back(bx.centre + r * q.cwiseProduct(bx.half_extents));
      }
    }
    return out;
  }
  // Procedural texture (RGB in [0, 1]) of a 3D point: smooth blobs ~6 cm.
  static Eigen::Vector3f Texture(const Eigen::Vector3d& p) {
    const double f = 2 * M_PI / 0.06;
    return Eigen::Vector3f(0.5 + 0.4 * std::sin(f * p.x()) * std::cos(f * 0.7 * p.z()),
                           0.5 + 0.4 * std::sin(f * (p.y() + 0.3 * p.z())),
                           0.5 + 0.4 * std::cos(f * 0.8 * (p.x() - p.y() + p.z())));
  }
};

struct RenderedFrame {
  CameraRig rig;
  std::vector<cv::Mat> images;  // CV_8UC3 BGR
  std::vector<cv::Mat> masks;   // CV_8UC1 0/255
};

// 8 cameras on a ring of radius 3.5 m at height 1 m looking at (0, 0, 1).
inline CameraRig TestRing(int width = 160, int height = 120, double fov_deg = 22.0,
                          int num_cameras = 8) {
  RingRigOptions o;
  o.num_cameras = num_cameras;
  o.radius_m = 3.5;
  o.height_m = 1.3;
  o.target_in_world = Eigen::Vector3d(0, 0, 1.0);
  o.width = width;
  o.height = height;
  o.horizontal_fov_deg = fov_deg;
  return MakeRingRig(o);
}

// Casts each pixel-centre ray of every camera: hit(o, d) gives the point whose
// texture colors the pixel (the ray's origin o, unit direction d), or false for
// the background.
inline RenderedFrame RenderRays(
    const CameraRig& rig,
    const std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&, Eigen::Vector3d*)>&
        hit) {
  RenderedFrame f;
  f.rig = rig;
  for (const Camera& cam : rig.cameras) {
    const int w = cam.intrinsics.width, h = cam.intrinsics.height;
    cv::Mat mask(h, w, CV_8UC1, cv::Scalar(0)), image(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
    const Eigen::Vector3d o = cam.CenterInWorld();
    const Eigen::Matrix3d world_from_cam = cam.cam_from_world.RotationMatrix().transpose();
    const auto& k = cam.intrinsics;
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const Eigen::Vector3d d =
            (world_from_cam * Eigen::Vector3d((c - k.cx) / k.fx, (r - k.cy) / k.fy, 1))
                .normalized();
        Eigen::Vector3d textured;
        if (!hit(o, d, &textured)) continue;
        mask.at<uint8_t>(r, c) = 255;
        const Eigen::Vector3f rgb = Scene::Texture(textured);
        image.at<cv::Vec3b>(r, c) = cv::Vec3b(cv::saturate_cast<uint8_t>(rgb.z() * 255),
                                              cv::saturate_cast<uint8_t>(rgb.y() * 255),
                                              cv::saturate_cast<uint8_t>(rgb.x() * 255));
      }
    }
    f.masks.push_back(mask);
    f.images.push_back(image);
  }
  return f;
}

inline RenderedFrame Render(const Scene& scene, const CameraRig& rig) {
  return RenderRays(
      rig, [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* textured) {
        const double t = scene.Hit(o, d);
        if (!std::isfinite(t)) return false;
        *textured = o + t * d;
        return true;
      });
}

// Several parts, each a scene moved by its motion (world = motion * scene
// point); the nearer part colors a pixel with its texture taken in its own scene
// coordinates, so that the texture moves with the part.
inline RenderedFrame RenderParts(const std::vector<std::pair<Scene, Rigid3d>>& parts,
                                 const CameraRig& rig) {
  return RenderRays(
      rig, [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* textured) {
        double best = std::numeric_limits<double>::infinity();
        for (const auto& [scene, motion] : parts) {
          const Rigid3d inverse = motion.Inverse();
          const Eigen::Vector3d os = inverse * o, ds = inverse.rotation * d;
          const double t = scene.Hit(os, ds);
          if (t < best) {
            best = t;
            *textured = os + t * ds;
          }
        }
        return std::isfinite(best);
      });
}

inline Scene OneSphere() { return Scene{{{Eigen::Vector3d(0.02, -0.03, 1.0), 0.3}}, {}}; }
inline Scene TwoSpheres() {
  return Scene{{{Eigen::Vector3d(-0.2, 0.05, 1.05), 0.17}, {Eigen::Vector3d(0.18, -0.1, 0.9), 0.2}},
               {}};
}
inline Scene OneBox() {
  return Scene{{}, {{Eigen::Vector3d(0.01, 0.02, 1.0), Eigen::Vector3d(0.25, 0.15, 0.3), 0.35}}};
}

// The three analytic scenes by index: 0 one sphere, 1 two spheres, 2 one box.
inline Scene SceneByIndex(int i) { return i == 0 ? OneSphere() : i == 1 ? TwoSpheres() : OneBox(); }

// The frame's cameras and masks as silhouette views.
inline std::vector<SilhouetteView> ViewsOf(const RenderedFrame& f) {
  std::vector<SilhouetteView> views;
  for (int i = 0; i < f.rig.size(); ++i) views.push_back({f.rig.cameras[i], f.masks[i]});
  return views;
}

// Size of one pixel (metres) at distance depth_m for the rig's focal length.
inline double PixelSizeM(const CameraRig& rig, double depth_m) {
  return depth_m / rig.cameras[0].intrinsics.fx;
}

}  // namespace sfsat::testing
