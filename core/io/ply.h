// PLY point clouds and triangle meshes (the format MeshLab, CloudCompare and
// Open3D read), used for gt/mesh_reference.ply and for visual hulls / CSPs.
//
// Layout written:
//   element vertex N: float x y z [float nx ny nz] [uchar red green blue] [int <label>]
//   element face M:   list uchar int vertex_indices      (only when there are faces)
// binary_little_endian by default, ascii on request. Colors are 8-bit sRGB in RGB
// order (not OpenCV's BGR). Positions in metres in whatever frame the caller uses
// (sfsat: world, Z up).
//
// The reader accepts ascii, binary_little_endian and binary_big_endian, any scalar
// type for the known vertex properties, extra properties and elements (skipped),
// "vertex_indices" or "vertex_index" face lists; polygons with more than three
// corners are split into a triangle fan. Errors name the file and what is wrong.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

struct PlyMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;        // empty, or one per vertex
  std::vector<std::array<uint8_t, 3>> colors;  // empty, or one per vertex; RGB
  std::vector<int> labels;                     // empty, or one per vertex (e.g. part id)
  std::vector<std::array<int, 3>> triangles;   // empty for a point cloud

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_triangles() const { return static_cast<int>(triangles.size()); }
  // Attribute sizes agree with the vertex count and faces index valid vertices.
  Status Check() const;
};

struct PlyWriteOptions {
  // binary_little_endian (compact, fast) or ascii (human-readable, ~3x larger).
  bool binary = true;
  // Name of the per-vertex int label property. "part" matches gt/mesh_reference.ply;
  // CloudCompare shows any extra property as a scalar field.
  std::string label_property = "part";
  std::vector<std::string> comments;  // one "comment" header line each (no newlines)

  Status Check() const;
};

Status WritePly(const std::string& path, const PlyMesh& mesh,
                const PlyWriteOptions& options = PlyWriteOptions());

struct PlyReadOptions {
  // Vertex property names taken as the label, first match wins.
  std::vector<std::string> label_properties = {"part", "label"};
};

StatusOr<PlyMesh> ReadPly(const std::string& path,
                          const PlyReadOptions& options = PlyReadOptions());

}  // namespace sfsat
