#include "core/model/model_points_ply.h"

#include <algorithm>
#include <cmath>

#include "core/io/ply.h"

namespace sfsat {

Status WriteModelPointsPly(const std::string& path, const std::vector<ModelPoint>& points) {
  PlyMesh mesh;
  mesh.positions.reserve(points.size());
  mesh.colors.reserve(points.size());
  mesh.labels.reserve(points.size());
  for (const ModelPoint& p : points) {
    mesh.positions.push_back(p.position_in_reference_m.cast<float>());
    std::array<uint8_t, 3> rgb;
    for (int i = 0; i < 3; ++i) {
      rgb[i] = static_cast<uint8_t>(std::lround(std::clamp(p.color_rgb[i], 0.0, 1.0) * 255.0));
    }
    mesh.colors.push_back(rgb);
    mesh.labels.push_back(p.part_id);
  }
  PlyWriteOptions options;
  options.label_property = "part";
  options.comments = {"sfsat articulated model points (reference frame, metres)"};
  return WritePly(path, mesh, options);
}

StatusOr<std::vector<ModelPoint>> ReadModelPointsPly(const std::string& path) {
  SFSAT_ASSIGN_OR_RETURN(const PlyMesh mesh, ReadPly(path));
  if (mesh.num_vertices() > 0 && mesh.colors.size() != mesh.positions.size()) {
    return Status::Error(path + ": element vertex: expected properties red, green, blue");
  }
  if (mesh.num_vertices() > 0 && mesh.labels.size() != mesh.positions.size()) {
    return Status::Error(path + ": element vertex: expected property 'part'");
  }
  std::vector<ModelPoint> points(mesh.positions.size());
  for (size_t i = 0; i < points.size(); ++i) {
    points[i].position_in_reference_m = mesh.positions[i].cast<double>();
    if (!points[i].position_in_reference_m.allFinite()) {
      return Status::Error(path + ": vertex " + std::to_string(i) +
                           ": property 'x/y/z': expected finite numbers");
    }
    for (int c = 0; c < 3; ++c) points[i].color_rgb[c] = mesh.colors[i][c] / 255.0;
    points[i].part_id = mesh.labels[i];
    if (points[i].part_id < 0) {
      return Status::Error(path + ": vertex " + std::to_string(i) +
                           ": property 'part': expected a non-negative part id");
    }
  }
  return points;
}

}  // namespace sfsat
