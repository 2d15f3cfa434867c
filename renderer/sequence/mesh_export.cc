#include "renderer/sequence/mesh_export.h"

#include <algorithm>
#include <cmath>

#include "core/io/ply.h"

namespace sfsat {

Status WritePosedMeshPly(const std::string& path, const Avatar& avatar,
                         const std::vector<BodyPart>& vertex_parts,
                         const std::vector<Eigen::Vector3f>& positions) {
  const AvatarMesh& mesh = avatar.mesh;
  if (positions.size() != mesh.positions.size() || vertex_parts.size() != mesh.positions.size()) {
    return Status::Error(path + ": posed positions / parts do not match the avatar's vertices");
  }
  PlyMesh ply;
  ply.positions = positions;
  ply.colors.resize(positions.size(), {200, 200, 200});
  if (mesh.colors.size() == positions.size()) {
    // Texture colors are not baked in: the vertex color is what the mesh carries.
    for (size_t i = 0; i < positions.size(); ++i) {
      for (int c = 0; c < 3; ++c) {
        ply.colors[i][c] =
            static_cast<uint8_t>(std::lround(std::clamp(mesh.colors[i][c], 0.0f, 1.0f) * 255.0f));
      }
    }
  }
  ply.labels.resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) ply.labels[i] = static_cast<int>(vertex_parts[i]);
  ply.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    ply.triangles.push_back(
        {static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
  }
  PlyWriteOptions options;
  options.comments = {"sfsat ground truth: avatar " + avatar.name + ", world frame Z up, metres"};
  return WritePly(path, ply, options);
}

}  // namespace sfsat
