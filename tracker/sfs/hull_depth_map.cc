#include "tracker/sfs/hull_depth_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "tracker/sfs/hull_visibility.h"
#include "tracker/sfs/parallel_for.h"
#include "tracker/sfs/silhouette_view.h"

namespace sfsat {
namespace {

// Bits of the empty (or out-of-grid) 6-neighbours of a voxel: bit 2a for the
// neighbour at -1 along axis a, bit 2a + 1 for +1.
uint8_t EmptyNeighbourBits(const VoxelGrid& g, const Eigen::Vector3i& v) {
  uint8_t bits = 0;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3i n = v;
    n[a] = v[a] - 1;
    if (!g.Occupied(n.x(), n.y(), n.z())) bits |= uint8_t(1u << (2 * a));
    n[a] = v[a] + 1;
    if (!g.Occupied(n.x(), n.y(), n.z())) bits |= uint8_t(1u << (2 * a + 1));
  }
  return bits;
}

// A footprint to splat: pixel cells [c0, c1] x [r0, r1] get near_depth.
struct Splat {
  int c0, c1, r0, r1;
  float near_depth;
};

// No bound anywhere (every test marches).
void Unbounded(HullDepthMap* map) {
  map->bounded = false;
  map->depth_m.clear();
  map->box_width = map->box_height = 0;
}

void SplatCamera(const VisualHull& hull, const std::vector<uint8_t>& empty_bits,
                 const Camera& camera, std::vector<Splat>* splats, HullDepthMap* map) {
  const VoxelGrid& g = hull.grid;
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  map->width = w;
  map->height = h;
  map->bounded = true;
  if (camera.intrinsics.HasDistortion()) {
    Unbounded(map);  // lens distortion bends the footprints
    return;
  }
  const ViewProjector projector(camera);
  const Eigen::Matrix3d& rot = projector.rotation();
  const Eigen::Vector3d centre = camera.CenterInWorld();
  const double s = g.voxel_size_m, half = 0.5 * s;
  const double fx = camera.intrinsics.fx, fy = camera.intrinsics.fy;
  const double cx = camera.intrinsics.cx, cy = camera.intrinsics.cy;
  const double depth_half = half * rot.row(2).lpNorm<1>();
  // Camera coordinates of voxel (i, j, k): q0 + i step_x + j step_y + k step_z.
  const Eigen::Vector3d q0 = projector.ToCamera(g.origin_in_world);
  const Eigen::Matrix3d steps = s * rot;  // columns: one voxel along x, y, z
  // Facing bits per axis (see the header comment): with the camera beyond a
  // voxel's slab on the low side the ray enters through the low face, and so
  // on; a camera within the slab may see both faces. Voxel slabs along axis a
  // are [c_a - s/2, c_a + s/2] with c_a = origin_a + s index_a.
  splats->clear();
  int box_c0 = w, box_c1 = -1, box_r0 = h, box_r1 = -1;
  for (size_t i = 0; i < hull.surface_voxels.size(); ++i) {
    const Eigen::Vector3i& v = hull.surface_voxels[i];
    uint8_t facing = 0;
    for (int a = 0; a < 3; ++a) {
      const double c_a = g.origin_in_world[a] + s * v[a];
      if (centre[a] < c_a + half) facing |= uint8_t(1u << (2 * a));
      if (centre[a] > c_a - half) facing |= uint8_t(1u << (2 * a + 1));
    }
    if (!(empty_bits[i] & facing)) continue;
    const Eigen::Vector3d q = q0 + steps * v.cast<double>();
    if (!(q.z() - depth_half > kMinDepthM)) {
      Unbounded(map);  // a voxel reaches the camera: rays start inside the hull
      return;
    }
    const double inv_z = 1.0 / q.z();
    const double xn = q.x() * inv_z, yn = q.y() * inv_z;
    const double u = fx * xn + cx, vv = fy * yn + cy;
    const double hu = half * fx * inv_z * (rot.row(0) - xn * rot.row(2)).lpNorm<1>();
    const double hv = half * fy * inv_z * (rot.row(1) - yn * rot.row(2)).lpNorm<1>();
    // Pixel cells [c - 1/2, c + 1/2) overlapping [u - hu, u + hu] (same in v).
    const double mu = hu + 0.5 + kDepthMapFootprintMarginPx;
    const double mv = hv + 0.5 + kDepthMapFootprintMarginPx;
    if (!(u + mu >= 0 && u - mu <= w - 1 && vv + mv >= 0 && vv - mv <= h - 1)) continue;
    Splat sp;
    sp.c0 = std::max(0, static_cast<int>(std::ceil(u - mu)));
    sp.c1 = std::min(w - 1, static_cast<int>(std::floor(u + mu)));
    sp.r0 = std::max(0, static_cast<int>(std::ceil(vv - mv)));
    sp.r1 = std::min(h - 1, static_cast<int>(std::floor(vv + mv)));
    if (sp.c0 > sp.c1 || sp.r0 > sp.r1) continue;
    // Rounded down so the stored value stays a lower bound.
    const double near = q.z() - depth_half;
    sp.near_depth = static_cast<float>(near);
    if (sp.near_depth > near) sp.near_depth = std::nextafter(sp.near_depth, 0.0f);
    box_c0 = std::min(box_c0, sp.c0);
    box_c1 = std::max(box_c1, sp.c1);
    box_r0 = std::min(box_r0, sp.r0);
    box_r1 = std::max(box_r1, sp.r1);
    splats->push_back(sp);
  }
  // The map covers the box of the footprints; beyond it no voxel projects.
  map->box_x = std::min(box_c0, w);
  map->box_y = std::min(box_r0, h);
  map->box_width = std::max(0, box_c1 - box_c0 + 1);
  map->box_height = std::max(0, box_r1 - box_r0 + 1);
  map->depth_m.assign(static_cast<size_t>(map->box_width) * map->box_height,
                      std::numeric_limits<float>::infinity());
  for (const Splat& sp : *splats) {
    for (int r = sp.r0; r <= sp.r1; ++r) {
      float* row =
          map->depth_m.data() + static_cast<size_t>(r - map->box_y) * map->box_width - map->box_x;
      for (int c = sp.c0; c <= sp.c1; ++c) row[c] = std::min(row[c], sp.near_depth);
    }
  }
}

}  // namespace

std::vector<HullDepthMap> BuildHullDepthMaps(const VisualHull& hull,
                                             const std::vector<Camera>& cameras, int num_threads) {
  const int64_t n = static_cast<int64_t>(hull.surface_voxels.size());
  std::vector<uint8_t> empty_bits(n);
  constexpr int64_t kChunk = 4096;
  const int64_t chunks = (n + kChunk - 1) / kChunk;
  ParallelFor(chunks, NumWorkers(num_threads, chunks), [&](int64_t chunk, int) {
    const int64_t end = std::min(n, (chunk + 1) * kChunk);
    for (int64_t i = chunk * kChunk; i < end; ++i) {
      empty_bits[i] = EmptyNeighbourBits(hull.grid, hull.surface_voxels[i]);
    }
  });
  std::vector<HullDepthMap> maps(cameras.size());
  const int64_t num_cameras = static_cast<int64_t>(cameras.size());
  const int workers = NumWorkers(num_threads, num_cameras);
  // Per-worker splat lists, each on its own cache line (pushed on every splat).
  struct alignas(64) Splats {
    std::vector<Splat> list;
  };
  std::vector<Splats> splats(workers);
  ParallelFor(num_cameras, workers, [&](int64_t c, int worker) {
    SplatCamera(hull, empty_bits, cameras[c], &splats[worker].list, &maps[c]);
  });
  return maps;
}

bool VisibleThroughHullWithDepthMap(const VoxelGrid& grid, const HullDepthMap& map,
                                    const ViewProjector& projector,
                                    const Eigen::Vector3d& camera_centre_in_world,
                                    const Eigen::Vector3d& p_in_world, double start_offset_voxels) {
  // Bounded maps exist only for distortion-free cameras: pinhole projection.
  const Eigen::Vector3d q = projector.ToCamera(p_in_world);
  if (!map.bounded || map.width == 0 || !(q.z() > kMinDepthM)) {
    return VisibleThroughHull(grid, p_in_world, camera_centre_in_world, start_offset_voxels);
  }
  const CameraIntrinsics& k = projector.intrinsics();
  const int c = PixelIndex(std::clamp(k.fx * q.x() / q.z() + k.cx, -1e8, 1e8));
  const int r = PixelIndex(std::clamp(k.fy * q.y() / q.z() + k.cy, -1e8, 1e8));
  if (c < 0 || r < 0 || c >= map.width || r >= map.height) {
    return VisibleThroughHull(grid, p_in_world, camera_centre_in_world, start_offset_voxels);
  }
  // As VisibleThroughHull: the march starts offset metres towards the camera.
  const Eigen::Vector3d to_camera = camera_centre_in_world - p_in_world;
  const double distance = to_camera.norm();
  const double offset = start_offset_voxels * grid.voxel_size_m;
  if (distance <= offset) return true;
  const double z = q.z();
  const double start_depth = z * (1.0 - offset / distance);
  const double bound = map.At(c, r);
  if (start_depth * (1.0 + 1e-9) < bound) return true;
  const Eigen::Vector3d start = p_in_world + to_camera * (offset / distance);
  const double end_depth = bound - 0.5 * grid.voxel_size_m;
  if (!(end_depth > 0) || !(end_depth < start_depth)) {
    return !SegmentHitsOccupiedVoxel(grid, start, camera_centre_in_world);
  }
  // The point of the ray at camera depth end_depth (depth is linear along it).
  const Eigen::Vector3d end = camera_centre_in_world - to_camera * (end_depth / z);
  return !SegmentHitsOccupiedVoxel(grid, start, end);
}

}  // namespace sfsat
