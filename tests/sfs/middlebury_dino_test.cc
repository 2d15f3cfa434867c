// The visual hull of the real Middlebury dinoSparseRing views (Cheung et al.
// Part I, visual hulls; docs/algorithms.md): the 15 views of
// dinoSR_good_silhouette_images.txt, silhouettes by the data set's recipe
// (MiddleburySilhouette; threshold 0.15, see below), the K [R t] calibration
// of dinoSR_par.txt, OutsideImagePolicy::kUnconstrained (the dino leaves three
// images across one side), centre carving at 0.3 mm.
//
// The choices and the figures behind them:
//  - Reprojection is the voxel solid rendered at pixel centres: a pixel is
//    drawn when its viewing ray crosses an occupied voxel (3D DDA). A voxel hull
//    leaks up to half a voxel footprint past the silhouette outline, so the
//    "outside" share is set by the voxel size: 1 mm (5 px here) puts 1.3-5.3 %
//    of the drawn pixels outside, 0.5 mm 0.7-2.9 %, 0.3 mm 0.5-1.8 %.
//    Conservative carving is fatter (0.3 mm: up to 4.1 % outside).
//  - Threshold 0.15 instead of the README's 0.19: at 0.19 the other views
//    carve 1.1 % of the silhouette pixels of views dinoSR0010-0012 (by 1-3 px:
//    dark shadowed rims thresholded away in some views), coverage 0.987-0.989;
//    at 0.15 the lowest coverage is 0.991. The README asks for conservative
//    thresholds because of the shadows; at 0.10 the dark backdrop leaks into
//    dinoSR0014-0016 (coverage drops to 0.945).
//  - The pixel convention of the file's K is OpenCV's (centres at integers):
//    shifting the principal point by +/-0.5 px changes the coverage by < 0.4 %.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "core/camera/middlebury_io.h"
#include "tracker/sfs/hull_visibility.h"
#include "tracker/sfs/middlebury_silhouette.h"
#include "tracker/sfs/visual_hull.h"

namespace sfsat {
namespace {

// The published tight bounding box of the dino (README.txt), metres.
const Eigen::Vector3d kBoxMin(-0.061897, -0.018874, -0.057845);
const Eigen::Vector3d kBoxMax(0.010897, 0.068227, 0.015495);

struct DinoHull {
  std::vector<SilhouetteView> views;
  VisualHull hull;
  Eigen::AlignedBox3d extent;  // of the occupied voxel centres
};

// Empty when the third-party data is absent (the tests then fail).
std::string DinoDir() {
  const std::string dir = std::string(SFSAT_SHARED_DATA_DIR) + "/multiview/dinoSparseRing";
  return std::filesystem::exists(dir + "/dinoSR_par.txt") ? dir : std::string();
}

const DinoHull& Dino() {
  static const DinoHull* dino = [] {
    auto* d = new DinoHull;
    const std::string dir = DinoDir();
    auto calib = ReadMiddleburyCalibration(dir + "/dinoSR_par.txt", 640, 480);
    EXPECT_TRUE(calib.ok()) << calib.message();
    if (!calib.ok()) return d;
    std::ifstream good_list(dir + "/dinoSR_good_silhouette_images.txt");
    std::vector<std::string> good;
    for (std::string name; good_list >> name;) good.push_back(name);
    EXPECT_EQ(good.size(), 15u);
    MiddleburySilhouetteOptions silhouette;
    silhouette.threshold = 0.15;
    for (size_t i = 0; i < calib->image_names.size(); ++i) {
      if (std::find(good.begin(), good.end(), calib->image_names[i]) == good.end()) continue;
      const cv::Mat bgr = cv::imread(dir + "/" + calib->image_names[i], cv::IMREAD_COLOR);
      EXPECT_EQ(bgr.cols, 640) << calib->image_names[i];
      if (bgr.cols != 640 || bgr.rows != 480) return d;
      d->views.push_back({calib->rig.cameras[i], MiddleburySilhouette(bgr, silhouette)});
    }
    VisualHullOptions options;
    options.voxel_size_m = 0.0003;
    options.outside_image = OutsideImagePolicy::kUnconstrained;
    options.compute_surface = false;
    auto hull = CarveVisualHull(d->views, options);
    EXPECT_TRUE(hull.ok()) << hull.message();
    if (!hull.ok()) return d;
    d->hull = std::move(*hull);
    const VoxelGrid& g = d->hull.grid;
    for (int z = 0; z < g.dims.z(); ++z)
      for (int y = 0; y < g.dims.y(); ++y)
        for (int x = 0; x < g.dims.x(); ++x)
          if (g.occupancy[g.Index(x, y, z)]) d->extent.extend(g.Center(x, y, z));
    return d;
  }();
  return *dino;
}

#define ASSERT_DINO_PRESENT()                                                                   \
  ASSERT_FALSE(DinoDir().empty()) << "third-party test data missing: " << SFSAT_SHARED_DATA_DIR \
                                  << "/multiview/dinoSparseRing (Middlebury dinoSparseRing)"

// The hull fills the published box on every side and lies inside it on every
// side but the bottom (y min; bounded by the box hull test below).
TEST(MiddleburyDinoTest, HullFillsThePublishedBoxAndLiesInsideItAboveTheBottom) {
  ASSERT_DINO_PRESENT();
  const DinoHull& d = Dino();
  ASSERT_EQ(d.views.size(), 15u);
  ASSERT_GT(d.hull.num_occupied_voxels, 1000000);
  const double tol = 0.005;
  for (int a = 0; a < 3; ++a) {
    std::printf("axis %d: hull [%.1f, %.1f] mm, box [%.1f, %.1f] mm\n", a, 1000 * d.extent.min()[a],
                1000 * d.extent.max()[a], 1000 * kBoxMin[a], 1000 * kBoxMax[a]);
    if (a != 1) {  // inside (y min: the box hull test below)
      EXPECT_GE(d.extent.min()[a], kBoxMin[a] - tol) << "axis " << a;
    }
    EXPECT_LE(d.extent.max()[a], kBoxMax[a] + tol) << "axis " << a;
    EXPECT_LE(d.extent.min()[a], kBoxMin[a] + tol) << "axis " << a;  // fills
    EXPECT_GE(d.extent.max()[a], kBoxMax[a] - tol) << "axis " << a;
  }
}

// The lowest point of the published box's own visual hull in these 15 cameras
// below the box's bottom face centre region: for every (x, z) of a grid over
// the box's footprint, bisection on y for the lowest point that projects inside
// the box's silhouette (the convex hull of its 8 projected corners) in every
// view; the set of such y on one vertical line is an interval (an intersection
// of convex cones), so bisection is exact to its tolerance. Independent of the
// carving code: only core's projection and OpenCV's convex hull.
double BoxHullLowestY(const std::vector<SilhouetteView>& views) {
  std::vector<std::vector<cv::Point2f>> box_silhouettes;
  for (const SilhouetteView& view : views) {
    std::vector<cv::Point2f> corners, hull;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d corner((i & 1 ? kBoxMax : kBoxMin).x(), (i & 2 ? kBoxMax : kBoxMin).y(),
                                   (i & 4 ? kBoxMax : kBoxMin).z());
      const auto uv = view.camera.Project(corner);
      EXPECT_TRUE(uv.has_value());
      if (uv) corners.emplace_back(uv->x(), uv->y());
    }
    cv::convexHull(corners, hull);
    box_silhouettes.push_back(hull);
  }
  auto inside_all = [&](const Eigen::Vector3d& p) {
    for (size_t v = 0; v < views.size(); ++v) {
      const auto uv = views[v].camera.Project(p);
      if (!uv ||
          cv::pointPolygonTest(box_silhouettes[v], cv::Point2f(uv->x(), uv->y()), false) < 0) {
        return false;
      }
    }
    return true;
  };
  double lowest = kBoxMin.y();
  const int n = 40;
  for (int i = 0; i <= n; ++i) {
    for (int k = 0; k <= n; ++k) {
      const double x = kBoxMin.x() + (kBoxMax.x() - kBoxMin.x()) * i / n;
      const double z = kBoxMin.z() + (kBoxMax.z() - kBoxMin.z()) * k / n;
      double in = kBoxMin.y() + 1e-6, out = kBoxMin.y() - 0.1;
      if (!inside_all({x, in, z}) || inside_all({x, out, z})) continue;
      while (in - out > 1e-5) {
        const double mid = 0.5 * (in + out);
        (inside_all({x, mid, z}) ? in : out) = mid;
      }
      lowest = std::min(lowest, in);
    }
  }
  return lowest;
}

// The bottom (y min) is the one side where the issue's "inside the box within
// 5 mm" cannot hold for this data set: the hull's bottom reaches ~7.5 mm below
// the box, the same at 1 mm and 0.3 mm voxels, with 15 or 16 views, thresholds
// 0.10-0.19, centre or conservative carving. The cause is the capture geometry,
// not the carving: every camera of the ring is 15-22 deg above the dino's
// bottom, so the bottom is bounded only by rays grazing its rim from above, and
// opposite grazing rays meet in a keel below the object (depth about
// half-width * tan(elevation)). Even the visual hull of the box itself has that
// keel, and since the dino lies inside the box, its silhouettes lie inside the
// box's and its hull inside the box's hull. So the oracle for the bottom is the
// box's own visual hull in the same cameras (BoxHullLowestY, computed without
// the carving code): the dino hull may not reach lower than it, give or take a
// voxel and a pixel of silhouette (0.25 mm at the dino). A hull that failed to
// carve below the object (a wrong outside-image policy, a dropped view) reaches
// far lower; the other five sides are held to 5 mm above.
TEST(MiddleburyDinoTest, HullBottomIsNoLowerThanTheVisualHullOfThePublishedBox) {
  ASSERT_DINO_PRESENT();
  const DinoHull& d = Dino();
  ASSERT_EQ(d.views.size(), 15u);
  const double box_hull_lowest = BoxHullLowestY(d.views);
  std::printf("bottom: dino hull %.2f mm, the box's visual hull %.2f mm, box %.2f mm\n",
              1000 * d.extent.min().y(), 1000 * box_hull_lowest, 1000 * kBoxMin.y());
  EXPECT_LT(box_hull_lowest, kBoxMin.y() - 0.005) << "the keel is deeper than 5 mm";
  EXPECT_GE(d.extent.min().y(), box_hull_lowest - d.hull.grid.voxel_size_m - 0.00025);
}

TEST(MiddleburyDinoTest, HullReprojectsOntoTheSilhouettes) {
  ASSERT_DINO_PRESENT();
  const DinoHull& d = Dino();
  ASSERT_EQ(d.views.size(), 15u);
  const int n = static_cast<int>(d.views.size());
  std::vector<double> coverage(n), outside_fraction(n);
  // Render the voxel solid at pixel centres, views split over two threads.
  auto render = [&](int first) {
    for (int i = first; i < n; i += 2) {
      const SilhouetteView& view = d.views[i];
      const Camera& cam = view.camera;
      const Eigen::Vector3d o = cam.CenterInWorld();
      // Only pixels whose rays can meet the grid: the projected grid box.
      const VoxelGrid& g = d.hull.grid;
      const Eigen::Vector3d lo = g.Center(0, 0, 0), hi = g.Center(g.dims - Eigen::Vector3i::Ones());
      double u_min = 1e300, u_max = -1e300, v_min = 1e300, v_max = -1e300;
      for (int c = 0; c < 8; ++c) {
        auto uv = cam.Project(Eigen::Vector3d(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                              c & 4 ? hi.z() : lo.z()));
        ASSERT_TRUE(uv.has_value());
        u_min = std::min(u_min, uv->x());
        u_max = std::max(u_max, uv->x());
        v_min = std::min(v_min, uv->y());
        v_max = std::max(v_max, uv->y());
      }
      const int c0 = std::clamp(int(u_min) - 2, 0, view.mask.cols);
      const int c1 = std::clamp(int(u_max) + 3, 0, view.mask.cols);
      const int r0 = std::clamp(int(v_min) - 2, 0, view.mask.rows);
      const int r1 = std::clamp(int(v_max) + 3, 0, view.mask.rows);
      // Every other row and column (a quarter of the pixels, ~30k silhouette
      // pixels per view): the fractions are estimated on that regular sample,
      // which keeps the test at a few seconds.
      int silhouette = 0, covered = 0, drawn = 0, outside = 0;
      for (int r = r0 + (r0 & 1); r < r1; r += 2) {
        for (int c = c0 + (c0 & 1); c < c1; c += 2) {
          const Eigen::Vector3d dir = cam.PixelRayInWorld(Eigen::Vector2d(c, r));
          const bool hit = SegmentHitsOccupiedVoxel(g, o, o + 2.0 * dir);
          const bool in = view.mask.at<uint8_t>(r, c) != 0;
          drawn += hit;
          covered += hit && in;
          outside += hit && !in;
        }
      }
      for (int r = 0; r < view.mask.rows; r += 2) {
        for (int c = 0; c < view.mask.cols; c += 2) silhouette += view.mask.at<uint8_t>(r, c) != 0;
      }
      coverage[i] = double(covered) / std::max(1, silhouette);
      outside_fraction[i] = double(outside) / std::max(1, drawn);
    }
  };
  std::thread worker(render, 1);
  render(0);
  worker.join();
  for (int i = 0; i < n; ++i) {
    std::printf("%s: coverage %.4f, outside %.4f\n", d.views[i].camera.name.c_str(), coverage[i],
                outside_fraction[i]);
    EXPECT_GE(coverage[i], 0.99) << d.views[i].camera.name;
    EXPECT_LE(outside_fraction[i], 0.02) << d.views[i].camera.name;
  }
}

}  // namespace
}  // namespace sfsat
