// Render throughput: 640x480, 8 ring cameras, color + labels + mask + depth with
// readback, for an ellipsoid test mesh of ~20k triangles covering ~20% of each
// image, on OSMesa and EGL, with and without the MSAA color pass. Reported as
// camera-frames/s (counter "camera_frames"). Also CPU skinning of the mesh.
//
// Run: ./render_benchmark --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "renderer/avatar/skinning.h"
#include "renderer/gl/malloc_config.h"
#include "renderer/render/frame_renderer.h"
#include "tests/renderer/render_test_scene.h"

namespace sfsat {
namespace {

constexpr int kCameras = 8;

const testing_scene::TestMesh& BenchmarkMesh() {
  // 2 * 101 * 100 ~ 20k triangles; 1 m x 1 m x 1.9 m at 3.5 m ~ 20% of 640x480.
  static const testing_scene::TestMesh mesh = testing_scene::MakeEllipsoid(
      Eigen::Vector3f(0.0f, 0.0f, 0.95f), Eigen::Vector3f(0.5f, 0.45f, 0.95f), 101, 100);
  return mesh;
}

std::vector<Camera> BenchmarkCameras() {
  return testing_scene::MakeRing(kCameras, 640, 480, 50.0 * M_PI / 180.0, 3.5, 1.4,
                                 Eigen::Vector3d(0, 0, 0.95));
}

void BM_RenderCameraFrames(benchmark::State& state) {
  ConfigureMallocForLlvmpipe();
  RenderOptions options;
  options.backend = state.range(0) == 0 ? GlBackend::kOsmesa : GlBackend::kEgl;
  options.color_samples = static_cast<int>(state.range(1));
  auto renderer = FrameRenderer::Create(options);
  if (!renderer.ok()) {
    state.SkipWithError(renderer.message().c_str());
    return;
  }
  const auto& t = BenchmarkMesh();
  if (!(*renderer)->SetMesh(t.mesh, t.parts).ok()) {
    state.SkipWithError("SetMesh failed");
    return;
  }
  const std::vector<Camera> cameras = BenchmarkCameras();
  RenderedView view;
  int64_t frames = 0;
  double coverage = 0;
  for (auto _ : state) {
    for (const Camera& camera : cameras) {
      const Status s = (*renderer)->Render(camera, t.mesh.positions, t.mesh.normals, &view);
      if (!s.ok()) {
        state.SkipWithError(s.message().c_str());
        return;
      }
      ++frames;
    }
    benchmark::DoNotOptimize(view.color_bgr.data);
  }
  for (const Camera& camera : cameras) {
    (void)(*renderer)->Render(camera, t.mesh.positions, t.mesh.normals, &view);
    coverage += cv::countNonZero(view.mask) / (640.0 * 480.0) / kCameras;
  }
  state.counters["camera_frames"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["coverage"] = coverage;
  state.counters["triangles"] = t.mesh.num_triangles();
  state.SetLabel(
      std::string(options.backend == GlBackend::kEgl ? "egl" : "osmesa") +
      (options.color_samples > 1 ? " msaa" + std::to_string(options.color_samples) : " no-msaa"));
}
BENCHMARK(BM_RenderCameraFrames)
    ->ArgNames({"egl", "samples"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 4})
    ->Args({1, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Skinning of the same mesh with 2 joints (the root translated, the child
// rotated), positions + normals.
void BM_SkinMesh(benchmark::State& state) {
  testing_scene::TestMesh t = BenchmarkMesh();
  for (int i = 0; i < t.mesh.num_vertices(); ++i) {
    const float w = std::clamp((t.mesh.positions[i].z() - 1.2f) / 0.3f, 0.0f, 1.0f);
    t.mesh.joints[i] = {0, 1, 0, 0};
    t.mesh.weights[i] = {1.0f - w, w, 0.0f, 0.0f};
  }
  std::vector<Eigen::Matrix4f> skin(2, Eigen::Matrix4f::Identity());
  skin[0].block<3, 1>(0, 3) = Eigen::Vector3f(0.1f, 0.2f, 0.0f);
  skin[1].block<3, 3>(0, 0) = Eigen::AngleAxisf(0.4f, Eigen::Vector3f::UnitX()).toRotationMatrix();
  std::vector<Eigen::Vector3f> positions, normals;
  for (auto _ : state) {
    SkinMesh(t.mesh, skin, &positions, &normals);
    benchmark::DoNotOptimize(positions.data());
  }
  state.counters["vertices"] = t.mesh.num_vertices();
}
BENCHMARK(BM_SkinMesh)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sfsat
