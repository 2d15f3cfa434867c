// glTF 2.0 avatars: write an Avatar as .glb, load any skinned glTF 2.0 file.
//
// Axes: sfsat is Z up (docs/design.md, Conventions), glTF is Y up. The writer maps sfsat
// (x, y, z) to glTF (x, z, -y) (a -90 deg rotation about X), the loader applies
// the inverse, glTF (x, y, z) -> sfsat (x, -z, y). Colors: glTF COLOR_0 and
// baseColorFactor are linear, Avatar colors are sRGB; both directions convert.
//
// Writer: one mesh with one primitive (POSITION, NORMAL, COLOR_0, TEXCOORD_0 +
// PNG texture when the avatar has one, JOINTS_0 as u16, WEIGHTS_0, u32
// indices), one skin whose joints are the skeleton joints in skeleton order
// (node i = joint i) with inverseBindMatrices, a material with a white base
// color (and the texture). The root joint node carries the axis rotation, so
// child joint nodes hold parent_from_joint_rest unchanged and any viewer opens
// the file upright.
//
// Loader (tinygltf): the default scene's node hierarchy with TRS or matrix
// transforms; every mesh node in the scene is merged into one AvatarMesh:
//  - skinned nodes (node.skin): per the glTF spec the node's own transform is
//    ignored and a vertex goes to sum_i w_i * world_from_joint_i * IBM_i * v;
//    JOINTS_0/WEIGHTS_0 (and _1) as u8/u16 and float/normalized ints, the 4
//    largest weights kept and renormalised; a vertex without a positive weight
//    is bound rigidly, and a primitive none of whose vertices has one is an
//    error (it would not follow the skeleton);
//  - unskinned mesh nodes below a joint (rigid parts, e.g. RobotExpressive's
//    limbs) are bound with weight 1 to their nearest ancestor joint (else the root);
//  - the skeleton is the union of all used skins' joints plus the ancestors
//    needed to connect them into one tree, parents first; joint frames are the
//    rest world transforms with scale removed (rotation by polar decomposition),
//    so node scales (RobotExpressive's 100) go into positions, not joints;
//  - rest pose = the nodes' default transforms: mesh.positions are the skinned
//    rest-pose world positions, so the skin matrix of joint j is
//    world_from_joint(pose)_j * world_from_joint(rest)_j^-1 (avatar.h);
//  - colors = material baseColorFactor x COLOR_0; baseColorTexture is kept as
//    the avatar texture when every primitive uses the same decoded image, and is
//    otherwise sampled into the vertex colors; images are decoded with OpenCV;
//  - morph targets, animations, cameras and lights are ignored; points and
//    lines primitives are skipped (both reported in `warnings`).
// glTF 1.0 (a GLB header version 1, asset.version "1.0") is refused. Errors
// name the file and the field: "RiggedSimple.glb: mesh 0 primitive 0: no
// JOINTS_0 attribute".
//
// The writer is gltf_writer.cc; the loader is gltf_reader.cc (file, node tree,
// skeleton, roles, placement) with gltf_mesh_reader.cc (mesh nodes, materials,
// textures) and gltf_accessors.cc (checked accessor reads).
#pragma once

#include <string>
#include <vector>

#include "core/util/status.h"
#include "renderer/avatar/avatar.h"

namespace sfsat {

// Writes the whole file through path + ".tmp" and a rename: a folder as path and a
// failed or short write (a full disk) are errors, and path is never left truncated.
Status WriteAvatarGlb(const std::string& path, const Avatar& avatar);

// Limits of the loader, checked before the data they bound is allocated or walked:
// the nesting of the file's JSON (.gltf text or the .glb JSON chunk), the nodes on
// a path from a root to a leaf (a human rig has about 30), and the elements of an
// accessor (its byte range is also checked against its bufferView and buffer).
inline constexpr int kMaxGltfJsonDepth = 64;
inline constexpr int kMaxGltfNodeDepth = 256;
inline constexpr size_t kMaxGltfAccessorElements = size_t{1} << 24;

struct GltfLoadOptions {
  // Metres per glTF unit, applied first (the glTF spec says metres: 1).
  double unit_scale_m = 1.0;
  // > 0: uniformly rescale so the rest-pose mesh's vertical extent is this
  // height; 0 keeps the file's size.
  double target_height_m = 0.0;
  // Rotate about +Z by the multiple of 90 deg that points the subject's right
  // side to +X (so it faces +Y), judged from the left/right shoulder and hip
  // joints' roles; no-op without them. glTF characters face +Z, which the axis
  // conversion alone turns into -Y.
  bool face_plus_y = true;
  // Translate so the lowest rest-pose vertex is on z = 0 (feet on the ground).
  bool place_on_ground = true;
  // Translate in x and y so the `pelvis` joint (by role), else the root joint,
  // is above the origin.
  bool centre_xy = true;

  Status Check() const;
};

// Loads a skinned glTF 2.0 avatar (.glb or .gltf). `roles` (nullable) sets
// Joint::role by joint name; without it joints named like a canonical role get
// that role. Non-fatal issues are appended to `warnings` (nullable).
StatusOr<Avatar> LoadGltfAvatar(const std::string& path, const RoleMap* roles,
                                const GltfLoadOptions& options = {},
                                std::vector<std::string>* warnings = nullptr);

}  // namespace sfsat
