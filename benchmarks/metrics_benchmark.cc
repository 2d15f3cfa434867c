// Metrics kernels: Chamfer of ~20k surface points against a ~20k-triangle mesh
// (the size of a 5 mm hull's surface and of the reference avatar), and its
// parts: building the BVH, exact point-to-surface queries, k-d tree queries,
// voxelization of the mesh for IoU; and the representation floor's per-frame fit of
// the paper's 22-DOF model to 14 true positions.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "core/skeleton/body_model.h"
#include "metrics/shape/mesh_inside.h"
#include "metrics/shape/mesh_surface_distance.h"
#include "metrics/shape/point_kd_tree.h"
#include "metrics/shape/shape_metrics.h"
#include "metrics/shape/surface_sampling.h"
#include "metrics/track/representation_floor.h"

namespace sfsat {
namespace {

// A closed, bumpy body-sized blob: a UV sphere of `rings` x `segments` quads
// (2 * rings * segments ~ 20k triangles), 0.9 x 0.3 x 0.2 m semi-axes.
TriangleMesh MakeBlob(int rings, int segments) {
  TriangleMesh mesh;
  mesh.positions_m.emplace_back(0, 0, 0.9);
  for (int r = 1; r < rings; ++r) {
    const double theta = std::numbers::pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * std::numbers::pi * s / segments;
      const double bump = 1.0 + 0.05 * std::sin(5 * theta) * std::cos(7 * phi);
      mesh.positions_m.emplace_back(0.3 * bump * std::sin(theta) * std::cos(phi),
                                    0.2 * bump * std::sin(theta) * std::sin(phi),
                                    0.9 * bump * std::cos(theta));
    }
  }
  mesh.positions_m.emplace_back(0, 0, -0.9);
  const int south = static_cast<int>(mesh.positions_m.size()) - 1;
  const auto ring_vertex = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    mesh.triangles.emplace_back(0, ring_vertex(1, s), ring_vertex(1, s + 1));
    mesh.triangles.emplace_back(south, ring_vertex(rings - 1, s + 1), ring_vertex(rings - 1, s));
  }
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = ring_vertex(r, s), b = ring_vertex(r, s + 1), c = ring_vertex(r + 1, s),
                d = ring_vertex(r + 1, s + 1);
      mesh.triangles.emplace_back(a, c, d);
      mesh.triangles.emplace_back(a, d, b);
    }
  }
  return mesh;
}

const TriangleMesh& Blob() {
  static const TriangleMesh mesh = MakeBlob(100, 100);  // 19,800 triangles
  return mesh;
}

// ~20k estimate points: surface samples pushed off the surface by up to 5 mm.
const std::vector<Eigen::Vector3d>& EstimatePoints() {
  static const std::vector<Eigen::Vector3d> points = [] {
    SurfaceSamplingOptions options;
    options.num_samples = 20000;
    options.seed = 5;
    std::vector<Eigen::Vector3d> p = SampleSurface(Blob(), options)->points_m;
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-0.005, 0.005);
    for (auto& x : p) x += Eigen::Vector3d(u(rng), u(rng), u(rng));
    return p;
  }();
  return points;
}

const std::vector<Eigen::Vector3d>& MeshSamples() {
  static const std::vector<Eigen::Vector3d> samples = [] {
    SurfaceSamplingOptions options;
    options.num_samples = 20000;
    return SampleSurface(Blob(), options)->points_m;
  }();
  return samples;
}

void BM_BuildMeshSurfaceDistance(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(MeshSurfaceDistance::Build(Blob()));
  state.counters["triangles"] = static_cast<double>(Blob().triangles.size());
}
BENCHMARK(BM_BuildMeshSurfaceDistance)->Unit(benchmark::kMillisecond);

void BM_PointToSurface20k(benchmark::State& state) {
  const MeshSurfaceDistance surface = *MeshSurfaceDistance::Build(Blob());
  for (auto _ : state) {
    double sum = 0;
    for (const auto& p : EstimatePoints()) sum += surface.Closest(p).distance_m;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["points"] = static_cast<double>(EstimatePoints().size());
}
BENCHMARK(BM_PointToSurface20k)->Unit(benchmark::kMillisecond);

void BM_KdTreeBuildAndQuery20k(benchmark::State& state) {
  for (auto _ : state) {
    const PointKdTree tree = *PointKdTree::Build(EstimatePoints());
    double sum = 0;
    for (const auto& q : MeshSamples()) sum += tree.Nearest(q).distance_m;
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_KdTreeBuildAndQuery20k)->Unit(benchmark::kMillisecond);

// The whole symmetric Chamfer: BVH + samples built once (as in EvaluateHull).
void BM_Chamfer20kPoints20kTriangles(benchmark::State& state) {
  const MeshSurfaceDistance surface = *MeshSurfaceDistance::Build(Blob());
  for (auto _ : state) {
    benchmark::DoNotOptimize(ComputeChamfer(EstimatePoints(), surface, MeshSamples()));
  }
}
BENCHMARK(BM_Chamfer20kPoints20kTriangles)->Unit(benchmark::kMillisecond);

// Including the BVH build and 20k-sample surface sampling.
void BM_ChamferFromScratch(benchmark::State& state) {
  SurfaceSamplingOptions sampling;
  sampling.num_samples = 20000;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeChamfer(EstimatePoints(), Blob(), sampling));
}
BENCHMARK(BM_ChamferFromScratch)->Unit(benchmark::kMillisecond);

// Voxelization at 5 mm over the blob's box (~130 x 90 x 370 voxels).
void BM_VoxelizeMesh5mm(benchmark::State& state) {
  VoxelGridGeometry grid;
  grid.origin_m = Eigen::Vector3d(-0.33, -0.23, -0.95);
  grid.voxel_size_m = 0.005;
  grid.dims = Eigen::Vector3i(132, 92, 380);
  int64_t occupied = 0;
  for (auto _ : state) {
    VoxelizationSummary summary;
    benchmark::DoNotOptimize(VoxelizeMesh(Blob(), grid, &summary));
    occupied = summary.num_occupied;
  }
  state.counters["voxels"] = static_cast<double>(grid.num_voxels());
  state.counters["occupied"] = static_cast<double>(occupied);
}
BENCHMARK(BM_VoxelizeMesh5mm)->Unit(benchmark::kMillisecond);

// The paper's model at a standing pose: joints, end sites and pivot (metres), hinge
// axes along x.
ArticulatedModel StandingBodyModel() {
  ArticulatedModel model = DefaultBodyModelStructure();
  const std::map<std::string, Eigen::Vector3d> joints = {
      {"left_shoulder", {-0.18, 0, 1.45}}, {"left_elbow", {-0.45, 0, 1.45}},
      {"right_shoulder", {0.18, 0, 1.45}}, {"right_elbow", {0.45, 0, 1.45}},
      {"left_hip", {-0.1, 0, 0.95}},       {"left_knee", {-0.1, 0.01, 0.52}},
      {"right_hip", {0.1, 0, 0.95}},       {"right_knee", {0.1, 0.01, 0.52}}};
  for (ModelJoint& joint : model.joints) joint.position_in_reference_m = joints.at(joint.role);
  const auto part = [](BodyPart p) { return static_cast<int>(p); };
  model.end_sites = {{"pelvis", part(BodyPart::kTorso), {0, 0, 1.0}},
                     {"head", part(BodyPart::kTorso), {0, 0, 1.7}},
                     {"left_wrist", part(BodyPart::kLeftLowerArm), {-0.7, 0, 1.45}},
                     {"right_wrist", part(BodyPart::kRightLowerArm), {0.7, 0, 1.45}},
                     {"left_ankle", part(BodyPart::kLeftShin), {-0.1, 0, 0.1}},
                     {"right_ankle", part(BodyPart::kRightShin), {0.1, 0, 0.1}}};
  model.torso_pivot_in_reference_m = Eigen::Vector3d(0, 0, 1.0);
  return model;
}

// One frame of the floor: truth at a random state, the solve started 0.05 rad / m
// off it in every DOF (a true motion a little outside the model's class).
void BM_FloorFit22Dof(benchmark::State& state) {
  const ArticulatedModel model = StandingBodyModel();
  const KinematicChain chain = *KinematicChain::FromModel(model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> truth(chain.num_dof());
  for (double& v : truth) v = 0.6 * u(rng);
  const std::vector<Rigid3d> motions = PartTransformsRigid3d(chain, truth);
  std::vector<PositionTarget> targets;
  for (const PositionRolePoint& point : PositionRolePoints(model)) {
    targets.push_back(
        {point.part, point.point_in_reference_m, motions[point.part] * point.point_in_reference_m});
  }
  std::vector<double> start = truth;
  for (double& v : start) v += 0.05 * u(rng);
  int iterations = 0;
  for (auto _ : state) {
    const FloorFit fit = FitStateToPositions(chain, targets, start, {});
    iterations = fit.iterations;
    benchmark::DoNotOptimize(fit.state.data());
  }
  state.counters["iterations"] = iterations;
  state.counters["targets"] = static_cast<double>(targets.size());
}
BENCHMARK(BM_FloorFit22Dof)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sfsat
