// The avatar surface as a PLY mesh for ground truth (gt/mesh_reference.ply and
// gt/meshes/<frame>.ply): vertices in world coordinates (metres), 8-bit RGB
// vertex colors, the body part of every vertex as property "part", and faces.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/util/status.h"
#include "renderer/avatar/avatar.h"

namespace sfsat {

// positions: the posed vertex positions (one per avatar vertex).
Status WritePosedMeshPly(const std::string& path, const Avatar& avatar,
                         const std::vector<BodyPart>& vertex_parts,
                         const std::vector<Eigen::Vector3f>& positions);

}  // namespace sfsat
