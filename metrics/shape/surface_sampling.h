// Area-weighted random sampling of a triangle mesh's surface.
//
// Each sample picks a triangle with probability proportional to its area, then
// a uniform point in it (barycentrics from two uniforms by the square-root
// map). The random stream is a fixed-seed std::mt19937_64 turned into doubles
// by bit arithmetic (not std::uniform_real_distribution), so the samples are
// the same on every platform for a given seed. Colors are interpolated with the
// barycentrics; the part label is that of the corner with the largest weight.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/util/status.h"
#include "metrics/shape/triangle_mesh.h"

namespace sfsat {

struct SurfaceSamplingOptions {
  // Number of samples. Ignored when spacing_m > 0. More samples resolve the
  // mesh -> estimate direction of Chamfer better, at linear cost.
  int num_samples = 20000;
  // When > 0: the number of samples is ceil(area / spacing_m^2), i.e. about
  // one sample per spacing_m x spacing_m patch of surface (capped at
  // max_samples).
  double spacing_m = 0.0;
  int max_samples = 5000000;
  uint64_t seed = 1;

  Status Check() const;
};

struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points_m;
  std::vector<int> triangles;                // triangle of each sample
  std::vector<Eigen::Vector3d> barycentric;  // of each sample in its triangle
  std::vector<Eigen::Vector3d> colors_rgb;   // empty when the mesh has no colors
  std::vector<int> part_labels;              // empty when the mesh has no labels
  int size() const { return static_cast<int>(points_m.size()); }
};

// Fails on an invalid mesh, a mesh of zero area, or invalid options.
StatusOr<SurfaceSamples> SampleSurface(const TriangleMesh& mesh,
                                       const SurfaceSamplingOptions& options);

}  // namespace sfsat
