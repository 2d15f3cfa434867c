#include "core/camera/camera.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/camera/rig.h"
#include "core/geometry/rotation.h"

#ifdef SFSAT_HAVE_OPENCV_CALIB3D
#include <opencv2/calib3d.hpp>
#endif

namespace sfsat {
namespace {

Camera DistortedCamera() {
  Camera camera;
  camera.name = "cam";
  camera.intrinsics.width = 640;
  camera.intrinsics.height = 480;
  camera.intrinsics.fx = 610.0;
  camera.intrinsics.fy = 605.0;
  camera.intrinsics.cx = 322.5;
  camera.intrinsics.cy = 238.25;
  camera.intrinsics.k1 = -0.21;
  camera.intrinsics.k2 = 0.07;
  camera.intrinsics.p1 = 0.0012;
  camera.intrinsics.p2 = -0.0008;
  camera.intrinsics.k3 = -0.01;
  camera.cam_from_world = LookAt(Eigen::Vector3d(2.0, -3.0, 1.5), Eigen::Vector3d(0.1, 0.2, 0.9));
  return camera;
}

// Random world points that land in front of the camera, spread over the image.
std::vector<Eigen::Vector3d> PointsInView(const Camera& camera, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-0.55, 0.55), depth(0.5, 8.0);
  std::vector<Eigen::Vector3d> points;
  const Rigid3d world_from_cam = camera.cam_from_world.Inverse();
  for (int i = 0; i < n; ++i) {
    const double z = depth(rng);
    points.push_back(world_from_cam * Eigen::Vector3d(xy(rng) * z, xy(rng) * z * 0.75, z));
  }
  return points;
}

#ifdef SFSAT_HAVE_OPENCV_CALIB3D
TEST(CameraTest, ProjectionMatchesOpenCvProjectPoints) {
  const Camera camera = DistortedCamera();
  const std::vector<Eigen::Vector3d> points = PointsInView(camera, 200, 7);
  std::vector<cv::Point3d> object;
  for (const auto& p : points) object.emplace_back(p.x(), p.y(), p.z());
  const Eigen::Vector3d rvec_e = AngleAxisFromQuaternion(camera.cam_from_world.rotation);
  const Eigen::Vector3d t = camera.cam_from_world.translation;
  const cv::Mat rvec = (cv::Mat_<double>(3, 1) << rvec_e.x(), rvec_e.y(), rvec_e.z());
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
  const CameraIntrinsics& c = camera.intrinsics;
  const cv::Mat k = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(object, rvec, tvec, k, dist, expected);
  double max_error_px = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const auto uv = camera.Project(points[i]);
    ASSERT_TRUE(uv.has_value());
    max_error_px =
        std::max(max_error_px, (*uv - Eigen::Vector2d(expected[i].x, expected[i].y)).norm());
  }
  EXPECT_LT(max_error_px, 1e-9);
}
#else
TEST(CameraTest, ProjectionMatchesOpenCvProjectPoints) {
  GTEST_SKIP() << "OpenCV calib3d is not installed; cannot compare with cv::projectPoints";
}
#endif

TEST(CameraTest, ProjectUnprojectRoundTripWithDistortion) {
  const Camera camera = DistortedCamera();
  double max_pixel_error = 0, max_ray_error = 0;
  for (const Eigen::Vector3d& p : PointsInView(camera, 300, 11)) {
    const auto uv = camera.Project(p);
    ASSERT_TRUE(uv.has_value());
    // Pixel -> normalized -> pixel.
    const Eigen::Vector2d xy = camera.PixelToNormalized(*uv);
    const Eigen::Vector3d p_in_cam = camera.cam_from_world * p;
    EXPECT_NEAR(xy.x(), p_in_cam.x() / p_in_cam.z(), 1e-10);
    EXPECT_NEAR(xy.y(), p_in_cam.y() / p_in_cam.z(), 1e-10);
    Eigen::Vector2d back;
    const Eigen::Vector3d on_ray(xy.x(), xy.y(), 1.0);
    ASSERT_TRUE(ProjectPointInCamera(camera.intrinsics, on_ray.data(), back.data()));
    max_pixel_error = std::max(max_pixel_error, (back - *uv).norm());
    // The world ray through the pixel points at the world point.
    const Eigen::Vector3d ray = camera.PixelRayInWorld(*uv);
    EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
    const Eigen::Vector3d to_point = (p - camera.CenterInWorld()).normalized();
    max_ray_error = std::max(max_ray_error, (ray - to_point).norm());
  }
  EXPECT_LT(max_pixel_error, 1e-9);
  EXPECT_LT(max_ray_error, 1e-10);
}

TEST(CameraTest, UndistortionCoversImageCorners) {
  const Camera camera = DistortedCamera();
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(639.5, 479.5),
                                       Eigen::Vector2d(0, 479), Eigen::Vector2d(320, 240)}) {
    const Eigen::Vector2d xy = camera.PixelToNormalized(pixel);
    Eigen::Vector2d back;
    const Eigen::Vector3d on_ray(xy.x(), xy.y(), 1.0);
    ASSERT_TRUE(ProjectPointInCamera(camera.intrinsics, on_ray.data(), back.data()));
    EXPECT_LT((back - pixel).norm(), 1e-9) << pixel.transpose();
  }
}

TEST(CameraTest, NoDistortionIsThePinholeModel) {
  Camera camera = DistortedCamera();
  camera.intrinsics.k1 = camera.intrinsics.k2 = camera.intrinsics.p1 = camera.intrinsics.p2 =
      camera.intrinsics.k3 = 0;
  const Eigen::Vector3d p(0.3, 0.1, 1.2);
  const Eigen::Vector3d pc = camera.cam_from_world * p;
  const Eigen::Vector3d h = camera.intrinsics.K() * pc;
  const auto uv = camera.Project(p);
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), h.x() / h.z(), 1e-10);
  EXPECT_NEAR(uv->y(), h.y() / h.z(), 1e-10);
  EXPECT_LT((camera.PixelToNormalized(*uv) - pc.head<2>() / pc.z()).norm(), 1e-14);
}

TEST(CameraTest, PointsBehindTheCameraDoNotProject) {
  const Camera camera = DistortedCamera();
  const Eigen::Vector3d behind = camera.CenterInWorld() - 2.0 * camera.AxisInWorld();
  EXPECT_FALSE(camera.Project(behind).has_value());
  EXPECT_FALSE(camera.Project(camera.CenterInWorld()).has_value());
  EXPECT_TRUE(camera.Project(camera.CenterInWorld() + camera.AxisInWorld()).has_value());
}

TEST(CameraTest, InImageUsesPixelEdges) {
  const Camera camera = DistortedCamera();
  EXPECT_TRUE(camera.InImage(Eigen::Vector2d(-0.5, -0.5)));
  EXPECT_FALSE(camera.InImage(Eigen::Vector2d(-0.51, 10)));
  EXPECT_TRUE(camera.InImage(Eigen::Vector2d(639.49, 479.49)));
  EXPECT_FALSE(camera.InImage(Eigen::Vector2d(639.5, 100)));
  EXPECT_FALSE(camera.InImage(Eigen::Vector2d(100, 479.5)));
}

TEST(CameraTest, JetProjectionDerivativesMatchNumericDifferences) {
  using Jet = ceres::Jet<double, 3>;
  const Camera camera = DistortedCamera();
  const double p[3] = {0.21, -0.13, 2.4};
  Jet pj[3];
  for (int i = 0; i < 3; ++i) pj[i] = Jet(p[i], i);
  Jet uv[2];
  ASSERT_TRUE(ProjectPointInCamera(camera.intrinsics, pj, uv));
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    double plus[3] = {p[0], p[1], p[2]}, minus[3] = {p[0], p[1], p[2]};
    plus[i] += h;
    minus[i] -= h;
    double uv_plus[2], uv_minus[2];
    ASSERT_TRUE(ProjectPointInCamera(camera.intrinsics, plus, uv_plus));
    ASSERT_TRUE(ProjectPointInCamera(camera.intrinsics, minus, uv_minus));
    for (int k = 0; k < 2; ++k) {
      const double numeric = (uv_plus[k] - uv_minus[k]) / (2 * h);
      EXPECT_NEAR(uv[k].v[i], numeric, 1e-5 * std::max(1.0, std::abs(numeric)));
    }
  }
}

}  // namespace
}  // namespace sfsat
