#include "renderer/avatar/iso_surface.h"

#include <algorithm>
#include <cmath>

namespace sfsat {
namespace {

// Cube corner c has offsets (c & 1, (c >> 1) & 1, (c >> 2) & 1).
// Faces list their corners counter-clockwise seen from outside the cube.
constexpr int kFaceCorners[6][4] = {
    {0, 4, 6, 2},  // -x
    {1, 3, 7, 5},  // +x
    {0, 1, 5, 4},  // -y
    {2, 6, 7, 3},  // +y
    {0, 2, 3, 1},  // -z
    {4, 5, 7, 6},  // +z
};

struct CubeEdges {
  int index[8][8];  // cube edge of a corner pair, -1 when not an edge
  int lower[12];    // lower corner of the edge
  int axis[12];     // 0 x, 1 y, 2 z
  CubeEdges() {
    for (auto& row : index)
      for (int& v : row) v = -1;
    int n = 0;
    for (int a = 0; a < 8; ++a) {
      for (int axis_bit = 0; axis_bit < 3; ++axis_bit) {
        if (a & (1 << axis_bit)) continue;
        const int b = a | (1 << axis_bit);
        index[a][b] = index[b][a] = n;
        lower[n] = a;
        axis[n] = axis_bit;
        ++n;
      }
    }
  }
};

const CubeEdges& Edges() {
  static const CubeEdges kEdges;
  return kEdges;
}

}  // namespace

IsoSurfaceMesh PolygonizeIsoSurface(const IsoSurfaceGrid& grid, const std::vector<float>& values,
                                    const std::function<double(const Eigen::Vector3d&)>& f) {
  IsoSurfaceMesh mesh;
  const int nx = grid.size.x(), ny = grid.size.y(), nz = grid.size.z();
  if (nx < 2 || ny < 2 || nz < 2) return mesh;
  const CubeEdges& edges = Edges();
  const auto node_index = [&](int i, int j, int k) {
    return static_cast<int64_t>(i) + static_cast<int64_t>(nx) * (j + static_cast<int64_t>(ny) * k);
  };
  const auto node_position = [&](int64_t n) {
    const int64_t i = n % nx, j = (n / nx) % ny, k = n / (static_cast<int64_t>(nx) * ny);
    return Eigen::Vector3d(grid.origin + grid.spacing_m * Eigen::Vector3d(i, j, k));
  };
  std::vector<int32_t> edge_vertex(static_cast<size_t>(nx) * ny * nz * 3, -1);
  const int64_t axis_step[3] = {1, nx, static_cast<int64_t>(nx) * ny};

  // Vertex on grid edge (node n0, axis), refined by two regula falsi steps.
  const auto edge_vertex_id = [&](int64_t n0, int axis) -> uint32_t {
    int32_t& id = edge_vertex[n0 * 3 + axis];
    if (id >= 0) return static_cast<uint32_t>(id);
    const int64_t n1 = n0 + axis_step[axis];
    const Eigen::Vector3d p0 = node_position(n0);
    const Eigen::Vector3d p1 = node_position(n1);
    double t0 = 0.0, t1 = 1.0;
    double f0 = values[n0], f1 = values[n1];
    const bool inside0 = f0 < 0.0;
    for (int iter = 0; iter < 2; ++iter) {
      const double t = t0 + (t1 - t0) * f0 / (f0 - f1);
      const double ft = f(p0 + t * (p1 - p0));
      if ((ft < 0.0) == inside0) {
        t0 = t;
        f0 = ft;
      } else {
        t1 = t;
        f1 = ft;
      }
      if (f0 == f1) break;
    }
    double t = (f0 != f1) ? t0 + (t1 - t0) * f0 / (f0 - f1) : 0.5 * (t0 + t1);
    t = std::clamp(t, 1e-3, 1.0 - 1e-3);
    id = static_cast<int32_t>(mesh.positions.size());
    mesh.positions.push_back(p0 + t * (p1 - p0));
    return static_cast<uint32_t>(id);
  };

  for (int k = 0; k + 1 < nz; ++k) {
    for (int j = 0; j + 1 < ny; ++j) {
      for (int i = 0; i + 1 < nx; ++i) {
        float v[8];
        int64_t corner_node[8];
        int num_inside = 0;
        for (int c = 0; c < 8; ++c) {
          corner_node[c] = node_index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          v[c] = values[corner_node[c]];
          num_inside += v[c] < 0.0f;
        }
        if (num_inside == 0 || num_inside == 8) continue;

        // next[e]: the cube edge that follows edge e in its oriented cycle.
        int next[12];
        std::fill(std::begin(next), std::end(next), -1);
        for (const auto& q : kFaceCorners) {
          int entry[2], exit[2], n_entry = 0, n_exit = 0;
          int face_edge[4];
          for (int m = 0; m < 4; ++m) {
            const int a = q[m], b = q[(m + 1) % 4];
            face_edge[m] = edges.index[a][b];
            const bool ia = v[a] < 0.0f, ib = v[b] < 0.0f;
            if (!ia && ib) entry[n_entry++] = m;
            if (ia && !ib) exit[n_exit++] = m;
          }
          if (n_entry == 1) {
            next[face_edge[entry[0]]] = face_edge[exit[0]];
          } else if (n_entry == 2) {
            // Asymptotic decider: sign of the bilinear interpolant at its saddle.
            const double a = v[q[0]], b = v[q[1]], c = v[q[2]], d = v[q[3]];
            const double saddle = (a * c - b * d) / (a + c - b - d);
            const bool inside_connected = saddle < 0.0;
            for (int e = 0; e < 2; ++e) {
              const int m = entry[e];
              const int target = inside_connected ? (m + 3) % 4 : (m + 1) % 4;
              next[face_edge[m]] = face_edge[target];
            }
          }
        }

        bool visited[12] = {false};
        for (int start = 0; start < 12; ++start) {
          if (next[start] < 0 || visited[start]) continue;
          uint32_t cycle[12];
          int n = 0;
          for (int e = start; !visited[e]; e = next[e]) {
            visited[e] = true;
            const int64_t n0 = corner_node[edges.lower[e]];
            cycle[n++] = edge_vertex_id(n0, edges.axis[e]);
          }
          if (n == 3) {
            mesh.triangles.push_back({cycle[0], cycle[1], cycle[2]});
          } else if (n == 4) {
            const auto& p = mesh.positions;
            if ((p[cycle[0]] - p[cycle[2]]).squaredNorm() <=
                (p[cycle[1]] - p[cycle[3]]).squaredNorm()) {
              mesh.triangles.push_back({cycle[0], cycle[1], cycle[2]});
              mesh.triangles.push_back({cycle[0], cycle[2], cycle[3]});
            } else {
              mesh.triangles.push_back({cycle[1], cycle[2], cycle[3]});
              mesh.triangles.push_back({cycle[1], cycle[3], cycle[0]});
            }
          } else {
            Eigen::Vector3d centre = Eigen::Vector3d::Zero();
            for (int m = 0; m < n; ++m) centre += mesh.positions[cycle[m]];
            const uint32_t c = static_cast<uint32_t>(mesh.positions.size());
            mesh.positions.push_back(centre / n);
            for (int m = 0; m < n; ++m) mesh.triangles.push_back({c, cycle[m], cycle[(m + 1) % n]});
          }
        }
      }
    }
  }
  return mesh;
}

}  // namespace sfsat
