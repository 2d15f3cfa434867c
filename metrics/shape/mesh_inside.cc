#include "metrics/shape/mesh_inside.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace sfsat {

double GeneralizedWindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  // Van Oosterom & Strackee (1983): tan(omega / 2) = a.(b x c) /
  //   (|a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b|).
  double total = 0.0;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto corners = mesh.Corners(t);
    const Eigen::Vector3d a = corners[0] - p;
    const Eigen::Vector3d b = corners[1] - p;
    const Eigen::Vector3d c = corners[2] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * std::numbers::pi);
}

bool PointInsideMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  return std::abs(GeneralizedWindingNumber(mesh, p)) > 0.5;
}

namespace {

// Sign of the 2D edge function of the directed edge p -> q at point c (positive
// when c is to the left), made identical, up to negation, for both directions of
// an edge: it is always evaluated with the lexicographically smaller endpoint
// first. A zero value is replaced by the sign the edge function takes at
// c + (eps, eps^2), eps -> 0+, a perturbation shared by every triangle, so each
// column point lies strictly on one side of every edge.
int EdgeSide(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& c) {
  const bool swap = (q.x() < p.x()) || (q.x() == p.x() && q.y() < p.y());
  const Eigen::Vector2d& s = swap ? q : p;
  const Eigen::Vector2d& e = swap ? p : q;
  const double ex = e.x() - s.x();
  const double ey = e.y() - s.y();
  const double value = ex * (c.y() - s.y()) - ey * (c.x() - s.x());
  int sign;
  if (value > 0.0) {
    sign = 1;
  } else if (value < 0.0) {
    sign = -1;
  } else if (ey != 0.0) {
    sign = ey < 0.0 ? 1 : -1;  // d/d(eps) of the edge function is -ey
  } else {
    sign = ex > 0.0 ? 1 : -1;  // then the eps^2 term: ex (ex == 0 cannot happen: distinct points)
  }
  return swap ? -sign : sign;
}

}  // namespace

StatusOr<OccupancyGrid> VoxelizeMesh(const TriangleMesh& mesh, const VoxelGridGeometry& geometry,
                                     VoxelizationSummary* summary) {
  SFSAT_RETURN_IF_ERROR(mesh.Check().WithContext("VoxelizeMesh"));
  SFSAT_RETURN_IF_ERROR(geometry.Check().WithContext("VoxelizeMesh"));
  const int nx = geometry.dims.x(), ny = geometry.dims.y(), nz = geometry.dims.z();
  const double size = geometry.voxel_size_m;
  const Eigen::Vector3d& origin = geometry.origin_m;
  // Crossings (z, +-1) per column i + nx * j.
  std::vector<std::vector<std::pair<double, int>>> columns(static_cast<size_t>(nx) * ny);

  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto corners = mesh.Corners(t);
    const Eigen::Vector2d a = corners[0].head<2>(), b = corners[1].head<2>(),
                          c = corners[2].head<2>();
    const double area2 = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    // A triangle parallel to the rays (or a projected point/segment) is never
    // crossed transversally; the perturbation rule lets its neighbours account
    // for the column points on its projection.
    if (area2 == 0.0 || a == b || b == c || c == a) continue;
    const int orientation = area2 > 0.0 ? 1 : -1;  // +1: normal has +z, the ray leaves
    const Eigen::Vector2d lo = a.cwiseMin(b).cwiseMin(c);
    const Eigen::Vector2d hi = a.cwiseMax(b).cwiseMax(c);
    // Columns whose centres can fall in the projection (clamped before the
    // integer conversion, so a mesh far from the grid cannot overflow).
    const auto first_column = [&](double v_m, double origin_m, int n) {
      return static_cast<int>(std::clamp(std::floor((v_m - origin_m) / size - 0.5), 0.0, n - 1.0));
    };
    const auto last_column = [&](double v_m, double origin_m, int n) {
      return static_cast<int>(std::clamp(std::ceil((v_m - origin_m) / size - 0.5), -1.0, n - 1.0));
    };
    const int i0 = first_column(lo.x(), origin.x(), nx), i1 = last_column(hi.x(), origin.x(), nx);
    const int j0 = first_column(lo.y(), origin.y(), ny), j1 = last_column(hi.y(), origin.y(), ny);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d point = geometry.Centre(i, j, 0).head<2>();
        const int s_ab = EdgeSide(a, b, point);
        const int s_bc = EdgeSide(b, c, point);
        const int s_ca = EdgeSide(c, a, point);
        if (s_ab != orientation || s_bc != orientation || s_ca != orientation) continue;
        // Height of the triangle's plane above the column point, by barycentrics.
        const auto edge = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
          return (q.x() - p.x()) * (point.y() - p.y()) - (q.y() - p.y()) * (point.x() - p.x());
        };
        const double w_a = edge(b, c), w_b = edge(c, a), w_c = edge(a, b);
        const double z =
            (w_a * corners[0].z() + w_b * corners[1].z() + w_c * corners[2].z()) / area2;
        columns[i + static_cast<size_t>(nx) * j].emplace_back(z, -orientation);
      }
    }
  }

  OccupancyGrid grid;
  grid.geometry = geometry;
  grid.occupancy.assign(static_cast<size_t>(geometry.num_voxels()), 0);
  VoxelizationSummary result;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      auto& crossings = columns[i + static_cast<size_t>(nx) * j];
      if (crossings.empty()) continue;
      std::sort(crossings.begin(), crossings.end());
      int total = 0;
      for (const auto& crossing : crossings) total += crossing.second;
      if (total != 0) ++result.num_unbalanced_columns;
      int winding = 0;
      size_t next = 0;
      for (int k = 0; k < nz; ++k) {
        const double z_centre = origin.z() + (k + 0.5) * size;
        while (next < crossings.size() && crossings[next].first < z_centre) {
          winding += crossings[next].second;
          ++next;
        }
        if (winding != 0) {
          grid.occupancy[geometry.Index(i, j, k)] = 1;
          ++result.num_occupied;
        }
      }
    }
  }
  if (summary != nullptr) *summary = result;
  return grid;
}

}  // namespace sfsat
