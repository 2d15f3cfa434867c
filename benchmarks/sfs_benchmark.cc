// SFS stages on one 8-camera 640x480 frame (issue 3 §6). Until a rendered
// avatar frame is wired in, the subject is an analytic "person" of 15
// ellipsoids (torso, pelvis, head, limbs, feet; 1.75 m tall) with a procedural
// texture, drawn exactly by casting each pixel-centre ray. Rig: core's default
// ring (8 cameras, radius 3.5 m, height 1.4 m, 50 deg horizontal FOV).
//
// Targets (2 cores): hull at 5 mm <= 10 ms; bounding edges + CSPs <= 30 ms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "core/camera/rig.h"
#include "tracker/sfs/bounding_edges.h"
#include "tracker/sfs/camera_frame.h"
#include "tracker/sfs/colored_surface_points.h"
#include "tracker/sfs/visual_hull.h"

namespace sfsat {
namespace {

struct Ellipsoid {
  Eigen::Vector3d centre, radii;
};

std::vector<Ellipsoid> Person() {
  std::vector<Ellipsoid> e = {
      {{0, 0, 1.25}, {0.17, 0.11, 0.27}},     // torso
      {{0, 0, 0.95}, {0.16, 0.10, 0.12}},     // pelvis
      {{0, 0.01, 1.64}, {0.09, 0.10, 0.12}},  // head
      {{0, 0, 1.52}, {0.05, 0.05, 0.06}},     // neck
  };
  for (double s : {-1.0, 1.0}) {
    e.push_back({{s * 0.09, 0, 0.68}, {0.075, 0.075, 0.22}});   // thigh
    e.push_back({{s * 0.09, 0, 0.26}, {0.055, 0.055, 0.22}});   // shank
    e.push_back({{s * 0.09, 0.05, 0.03}, {0.05, 0.11, 0.03}});  // foot
    e.push_back({{s * 0.23, 0, 1.30}, {0.05, 0.05, 0.16}});     // upper arm
    e.push_back({{s * 0.25, 0.03, 1.00}, {0.04, 0.04, 0.15}});  // forearm
  }
  return e;
}

double Hit(const std::vector<Ellipsoid>& es, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const Ellipsoid& e : es) {
    const Eigen::Vector3d oc = (o - e.centre).cwiseQuotient(e.radii), dd = d.cwiseQuotient(e.radii);
    const double a = dd.squaredNorm(), b = oc.dot(dd), c = oc.squaredNorm() - 1;
    const double disc = b * b - a * c;
    if (disc < 0) continue;
    const double t = (-b - std::sqrt(disc)) / a;
    if (t > 0) best = std::min(best, t);
  }
  return best;
}

struct BenchFrame {
  CameraRig rig;
  std::vector<cv::Mat> images, masks;
  FrameObservation observation;
  VisualHull hull;
  BoundingEdgeResult edges;
};

const BenchFrame& Frame() {
  static const BenchFrame* frame = [] {
    auto* f = new BenchFrame;
    f->rig = MakeRingRig(RingRigOptions());
    const auto person = Person();
    for (const Camera& cam : f->rig.cameras) {
      const auto& k = cam.intrinsics;
      cv::Mat mask(k.height, k.width, CV_8UC1, cv::Scalar(0));
      cv::Mat image(k.height, k.width, CV_8UC3, cv::Scalar(20, 20, 20));
      const Eigen::Vector3d o = cam.CenterInWorld();
      const Eigen::Matrix3d world_from_cam = cam.cam_from_world.RotationMatrix().transpose();
      for (int r = 0; r < k.height; ++r) {
        for (int c = 0; c < k.width; ++c) {
          const Eigen::Vector3d d =
              (world_from_cam * Eigen::Vector3d((c - k.cx) / k.fx, (r - k.cy) / k.fy, 1))
                  .normalized();
          const double t = Hit(person, o, d);
          if (!std::isfinite(t)) continue;
          const Eigen::Vector3d p = o + t * d;
          const double w = 2 * M_PI / 0.08;
          mask.at<uint8_t>(r, c) = 255;
          image.at<cv::Vec3b>(r, c) = cv::Vec3b(
              cv::saturate_cast<uint8_t>(128 + 100 * std::sin(w * p.x()) * std::cos(w * p.z())),
              cv::saturate_cast<uint8_t>(128 + 100 * std::sin(w * (p.y() + 0.5 * p.z()))),
              cv::saturate_cast<uint8_t>(128 + 100 * std::cos(w * (p.x() - p.y()))));
        }
      }
      f->masks.push_back(mask);
      f->images.push_back(image);
    }
    f->observation = *PrepareFrame(f->rig, f->images, f->masks, PrepareOptions());
    f->hull = *CarveVisualHull(f->observation, VisualHullOptions());
    BoundingEdgeOptions edge_options;
    edge_options.boundary_step_px = 2;
    edge_options.bounding_box = f->hull.bounding_box;
    f->edges = *ComputeBoundingEdges(SilhouetteViews(f->observation), edge_options);
    return f;
  }();
  return *frame;
}

void BM_PrepareFrame(benchmark::State& state) {
  const BenchFrame& f = Frame();
  for (auto _ : state) {
    auto obs = PrepareFrame(f.rig, f.images, f.masks, PrepareOptions());
    benchmark::DoNotOptimize(obs);
  }
}
BENCHMARK(BM_PrepareFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CarveHull(benchmark::State& state) {
  const BenchFrame& f = Frame();
  VisualHullOptions options;
  options.voxel_size_m = state.range(0) * 1e-3;
  options.coarse_to_fine = state.range(1) != 0;
  int64_t occupied = 0, surface = 0, voxels = 0;
  for (auto _ : state) {
    auto hull = CarveVisualHull(f.observation, options);
    occupied = hull->num_occupied_voxels;
    surface = hull->num_surface_voxels;
    voxels = hull->grid.num_voxels();
  }
  state.counters["occupied_voxels"] = occupied;
  state.counters["surface_voxels"] = surface;
  state.counters["grid_voxels"] = voxels;
}
BENCHMARK(BM_CarveHull)
    ->Args({5, 1})
    ->Args({10, 1})
    ->Args({5, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_BoundingEdges(benchmark::State& state) {
  const BenchFrame& f = Frame();
  BoundingEdgeOptions options;
  options.boundary_step_px = static_cast<int>(state.range(0));
  options.bounding_box = f.hull.bounding_box;
  const auto views = SilhouetteViews(f.observation);
  int edges = 0, rays = 0;
  for (auto _ : state) {
    auto r = ComputeBoundingEdges(views, options);
    edges = r->num_edges;
    rays = r->num_rays;
  }
  state.counters["rays"] = rays;
  state.counters["edges"] = edges;
}
BENCHMARK(BM_BoundingEdges)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Csps(benchmark::State& state) {
  const BenchFrame& f = Frame();
  CspOptions options;
  options.visibility_spacing_m = state.range(0) * 1e-3;
  int csps = 0;
  for (auto _ : state) {
    auto r = ExtractColoredSurfacePoints(f.observation, f.hull, f.edges, options);
    csps = r->num_csps;
  }
  state.counters["edges"] = f.edges.num_edges;
  state.counters["csps"] = csps;
}
BENCHMARK(BM_Csps)->Arg(0)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace sfsat
