#include "metrics/shape/surface_sampling.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace sfsat {

Status SurfaceSamplingOptions::Check() const {
  if (spacing_m < 0.0 || !std::isfinite(spacing_m)) {
    return Status::Error("SurfaceSamplingOptions.spacing_m must be >= 0 and finite");
  }
  if (spacing_m == 0.0 && num_samples < 1) {
    return Status::Error("SurfaceSamplingOptions.num_samples must be >= 1 (or set spacing_m)");
  }
  if (max_samples < 1) return Status::Error("SurfaceSamplingOptions.max_samples must be >= 1");
  return Status::Ok();
}

namespace {
// Uniform double in [0, 1) from the top 53 bits.
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
}  // namespace

StatusOr<SurfaceSamples> SampleSurface(const TriangleMesh& mesh,
                                       const SurfaceSamplingOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check());
  SFSAT_RETURN_IF_ERROR(mesh.Check().WithContext("SampleSurface"));
  const int num_triangles = static_cast<int>(mesh.triangles.size());
  std::vector<double> cumulative_area(num_triangles);
  double total = 0.0;
  for (int t = 0; t < num_triangles; ++t) {
    const auto c = mesh.Corners(t);
    total += 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
    cumulative_area[t] = total;
  }
  if (!(total > 0.0)) return Status::Error("SampleSurface: the mesh has zero surface area");
  int count = options.num_samples;
  if (options.spacing_m > 0.0) {
    const double n = std::ceil(total / (options.spacing_m * options.spacing_m));
    count = static_cast<int>(std::min<double>(n, options.max_samples));
  }
  count = std::min(count, options.max_samples);

  SurfaceSamples samples;
  samples.points_m.reserve(count);
  samples.triangles.reserve(count);
  samples.barycentric.reserve(count);
  std::mt19937_64 rng(options.seed);
  for (int s = 0; s < count; ++s) {
    const double target = Uniform(rng) * total;
    int t =
        static_cast<int>(std::upper_bound(cumulative_area.begin(), cumulative_area.end(), target) -
                         cumulative_area.begin());
    t = std::min(t, num_triangles - 1);
    // Uniform point in the triangle: u = 1 - sqrt(r1), v = sqrt(r1) (1 - r2), w = sqrt(r1) r2.
    const double root = std::sqrt(Uniform(rng));
    const double r2 = Uniform(rng);
    const Eigen::Vector3d bary(1.0 - root, root * (1.0 - r2), root * r2);
    const auto c = mesh.Corners(t);
    samples.points_m.push_back(bary[0] * c[0] + bary[1] * c[1] + bary[2] * c[2]);
    samples.triangles.push_back(t);
    samples.barycentric.push_back(bary);
    const Eigen::Vector3i& f = mesh.triangles[t];
    if (mesh.has_colors()) {
      samples.colors_rgb.push_back(bary[0] * mesh.colors_rgb[f[0]] +
                                   bary[1] * mesh.colors_rgb[f[1]] +
                                   bary[2] * mesh.colors_rgb[f[2]]);
    }
    if (mesh.has_part_labels()) {
      int corner = 0;
      bary.maxCoeff(&corner);
      samples.part_labels.push_back(mesh.part_labels[f[corner]]);
    }
  }
  return samples;
}

}  // namespace sfsat
