// TriangleMesh: the reference surface that estimates are scored against.
//
// A mesh as metrics needs it: vertex positions (metres, world frame, Z up),
// triangles (vertex indices, counter-clockwise seen from outside, so normals
// point out), and optional per-vertex colors (RGB in [0, 1]) and body-part
// labels (core/skeleton/body_model.h ids, 0 = none). The ground truth
// gt/mesh_reference.ply (and per-frame gt/meshes/<frame>.ply) are read into it.
//
// The metrics that need a closed surface (voxelization, point-in-mesh) assume a
// watertight, consistently oriented mesh or a union of such components (they
// may overlap: inside tests use the nonzero winding rule).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> positions_m;
  std::vector<Eigen::Vector3i> triangles;   // indices into positions_m
  std::vector<Eigen::Vector3d> colors_rgb;  // empty, or one per vertex, RGB in [0, 1]
  std::vector<int> part_labels;             // empty, or one per vertex

  bool has_colors() const { return !colors_rgb.empty(); }
  bool has_part_labels() const { return !part_labels.empty(); }
  // The three corners of triangle t.
  std::array<Eigen::Vector3d, 3> Corners(int t) const {
    const Eigen::Vector3i& f = triangles[t];
    return {positions_m[f[0]], positions_m[f[1]], positions_m[f[2]]};
  }

  // OK when there is at least one vertex and one triangle, every index is in
  // range, every position is finite, and the optional attributes are either
  // empty or have one entry per vertex (colors finite, in [0, 1]).
  Status Check() const;
};

// Total area of the triangles, m^2.
double SurfaceArea(const TriangleMesh& mesh);
// Axis-aligned bounds of the vertices; mesh must have a vertex.
void MeshBounds(const TriangleMesh& mesh, Eigen::Vector3d* min_m, Eigen::Vector3d* max_m);

// Reads a PLY mesh through core/io/ply.h (ascii or binary; x y z, optional
// red green blue converted from 8-bit to [0, 1], optional "part"/"label").
// Errors name the file and what is missing or wrong (e.g. no faces); the
// result passes Check().
StatusOr<TriangleMesh> ReadTriangleMeshPly(const std::string& path);

}  // namespace sfsat
