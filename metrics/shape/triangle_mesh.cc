#include "metrics/shape/triangle_mesh.h"

#include <Eigen/Geometry>
#include <limits>
#include <sstream>

#include "core/io/ply.h"

namespace sfsat {

Status TriangleMesh::Check() const {
  if (positions_m.empty()) return Status::Error("mesh has no vertices");
  if (triangles.empty()) return Status::Error("mesh has no faces (triangles)");
  const int num_vertices = static_cast<int>(positions_m.size());
  for (int v = 0; v < num_vertices; ++v) {
    if (!positions_m[v].allFinite()) {
      std::ostringstream msg;
      msg << "mesh vertex " << v << " has a non-finite position";
      return Status::Error(msg.str());
    }
  }
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int index = triangles[t][k];
      if (index < 0 || index >= num_vertices) {
        std::ostringstream msg;
        msg << "mesh triangle " << t << " has vertex index " << index << ", expected 0.."
            << num_vertices - 1;
        return Status::Error(msg.str());
      }
    }
  }
  if (!colors_rgb.empty()) {
    if (colors_rgb.size() != positions_m.size()) {
      std::ostringstream msg;
      msg << "mesh has " << colors_rgb.size() << " colors for " << num_vertices << " vertices";
      return Status::Error(msg.str());
    }
    for (int v = 0; v < num_vertices; ++v) {
      const Eigen::Vector3d& c = colors_rgb[v];
      if (!c.allFinite() || (c.array() < 0.0).any() || (c.array() > 1.0).any()) {
        std::ostringstream msg;
        msg << "mesh vertex " << v << " has color " << c.transpose() << ", expected RGB in [0, 1]";
        return Status::Error(msg.str());
      }
    }
  }
  if (!part_labels.empty() && part_labels.size() != positions_m.size()) {
    std::ostringstream msg;
    msg << "mesh has " << part_labels.size() << " part labels for " << num_vertices << " vertices";
    return Status::Error(msg.str());
  }
  return Status::Ok();
}

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto c = mesh.Corners(t);
    area += 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
  }
  return area;
}

void MeshBounds(const TriangleMesh& mesh, Eigen::Vector3d* min_m, Eigen::Vector3d* max_m) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& p : mesh.positions_m) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  *min_m = lo;
  *max_m = hi;
}

StatusOr<TriangleMesh> ReadTriangleMeshPly(const std::string& path) {
  SFSAT_ASSIGN_OR_RETURN(const PlyMesh ply, ReadPly(path));
  TriangleMesh mesh;
  mesh.positions_m.reserve(ply.positions.size());
  for (const Eigen::Vector3f& p : ply.positions) mesh.positions_m.push_back(p.cast<double>());
  mesh.triangles.reserve(ply.triangles.size());
  for (const auto& f : ply.triangles) mesh.triangles.emplace_back(f[0], f[1], f[2]);
  mesh.colors_rgb.reserve(ply.colors.size());
  for (const auto& c : ply.colors)
    mesh.colors_rgb.emplace_back(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
  mesh.part_labels = ply.labels;
  SFSAT_RETURN_IF_ERROR(mesh.Check().WithContext(path));
  return mesh;
}

}  // namespace sfsat
