// Watertight polygonization of an implicit surface f(p) = 0 sampled on a grid.
//
// The inside of the surface is f < 0 (a signed-distance-like function); f == 0
// at a grid node counts as outside. The result is a closed, 2-manifold triangle
// mesh whenever the zero set does not touch the grid's boundary (keep f > 0
// there): it is a marching-cubes variant whose cube polygons are derived from
// the cube faces, not from a lookup table:
//  - on each cube face the sign changes are joined by segments; a face with
//    four sign changes is resolved by the asymptotic decider, which depends only
//    on the face's four values, so both cubes sharing the face agree (no cracks);
//  - the segments of a cube form closed, oriented cycles (the orientation follows
//    from the face's outward winding); a cycle of 3 vertices is one triangle, of
//    4 two triangles, and longer cycles are fanned around an added centre vertex.
//    Every mesh edge is then either a face segment (shared by exactly two cubes)
//    or interior to one cube, which makes the mesh manifold by construction.
// Triangles wind counter-clockwise seen from outside (f > 0). Vertices lie on
// grid edges, refined by regula falsi on f; centre vertices are cycle centroids.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace sfsat {

struct IsoSurfaceGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // position of node (0, 0, 0), metres
  double spacing_m = 0.01;                           // node spacing along every axis
  Eigen::Vector3i size = Eigen::Vector3i::Zero();    // number of nodes along x, y, z (>= 2)
};

struct IsoSurfaceMesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<uint32_t, 3>> triangles;  // CCW seen from outside (f > 0)
};

// Grid values in x-fastest order: values[i + size.x * (j + size.y * k)].
// `f` is used to refine vertices along their grid edge (a few extra calls per vertex).
IsoSurfaceMesh PolygonizeIsoSurface(const IsoSurfaceGrid& grid, const std::vector<float>& values,
                                    const std::function<double(const Eigen::Vector3d&)>& f);

}  // namespace sfsat
