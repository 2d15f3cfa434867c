// Avatar: a skinned, colored triangle mesh on a skeleton, in sfsat's world frame.
//
// Conventions:
//  - World frame Z up, metres; the subject stands on z = 0 near the origin at the
//    rest pose, facing +Y with its right side towards +X. glTF (Y up) is
//    converted once at import.
//  - The rest pose (SkeletonPose::Rest) is the bind pose: mesh.positions are the
//    rest-pose world positions. The skin matrix of joint j at a pose is
//      world_from_joint(pose)[j] * world_from_joint(rest)[j]^-1
//    and a vertex moves by the weighted sum of its joints' skin matrices (LBS).
//  - Vertex colors are linear-free 8-bit sRGB stored as floats in [0, 1], RGB order.
//    When a texture is present the color is texture(uv) * vertex color.
//  - Joint indices of vertices index Avatar::skeleton directly.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/skeleton/body_model.h"
#include "core/skeleton/skeleton.h"

namespace sfsat {

constexpr int kMaxInfluences = 4;

struct AvatarMesh {
  std::vector<Eigen::Vector3f> positions;  // rest pose, world, metres
  std::vector<Eigen::Vector3f> normals;    // rest pose, unit
  std::vector<Eigen::Vector3f> colors;     // RGB in [0, 1]
  std::vector<Eigen::Vector2f> uvs;        // empty when untextured; glTF convention (v down)
  std::vector<std::array<uint32_t, 3>> triangles;            // counter-clockwise seen from outside
  std::vector<std::array<uint16_t, kMaxInfluences>> joints;  // skeleton joint indices
  std::vector<std::array<float, kMaxInfluences>> weights;    // sum to 1
  cv::Mat texture;                                           // CV_8UC3 BGR, empty when untextured

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_triangles() const { return static_cast<int>(triangles.size()); }
};

struct Avatar {
  std::string name;
  Skeleton skeleton;  // joints carry their canonical role (Joint::role) where mapped
  AvatarMesh mesh;

  // Body part of each vertex: the part (body_model.h) of its largest-weight joint.
  std::vector<BodyPart> VertexParts() const;
};

// Role map: canonical role -> the avatar's own joint name (YAML: `left_elbow:
// mixamorig:LeftForeArm`).
using RoleMap = std::map<std::string, std::string>;
// Reads a role map YAML; errors name the file and the key.
StatusOr<RoleMap> ReadRoleMap(const std::string& path);
// Sets Joint::role from the map; fails naming any role whose joint is missing.
Status ApplyRoleMap(const RoleMap& roles, Skeleton* skeleton);

}  // namespace sfsat
