// WriteAvatarGlb (gltf_io.h): the avatar as one mesh with one primitive, one
// skin over the skeleton's joints and a material, in a binary glTF.
#include <tiny_gltf.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/io/text_file.h"
#include "renderer/avatar/gltf_conventions.h"
#include "renderer/avatar/gltf_io.h"

namespace sfsat {
namespace {

using Mat4 = Eigen::Matrix4d;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

size_t AppendBytes(std::vector<unsigned char>* buffer, const void* data, size_t size) {
  while (buffer->size() % 4 != 0) buffer->push_back(0);
  const size_t offset = buffer->size();
  buffer->resize(offset + size);
  if (size > 0) std::memcpy(buffer->data() + offset, data, size);
  return offset;
}

int AddView(tinygltf::Model* model, const void* data, size_t size, int target) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = AppendBytes(&model->buffers[0].data, data, size);
  view.byteLength = size;
  view.target = target;
  model->bufferViews.push_back(view);
  return static_cast<int>(model->bufferViews.size()) - 1;
}

int AddAccessor(tinygltf::Model* model, int view, int component_type, int type, size_t count,
                bool normalized = false) {
  tinygltf::Accessor accessor;
  accessor.bufferView = view;
  accessor.byteOffset = 0;
  accessor.componentType = component_type;
  accessor.type = type;
  accessor.count = count;
  accessor.normalized = normalized;
  model->accessors.push_back(accessor);
  return static_cast<int>(model->accessors.size()) - 1;
}

// A vertex attribute of floats in an ARRAY_BUFFER view of its own.
int AddFloatAttribute(tinygltf::Model* model, const std::vector<float>& values, int type,
                      size_t count) {
  return AddAccessor(model,
                     AddView(model, values.data(), values.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                     TINYGLTF_COMPONENT_TYPE_FLOAT, type, count);
}

Status CheckAvatarForWriting(const Avatar& avatar) {
  const AvatarMesh& m = avatar.mesh;
  const size_t n = m.positions.size();
  if (n == 0 || m.triangles.empty()) return Status::Error("avatar has no mesh");
  if (m.normals.size() != n || m.colors.size() != n || m.joints.size() != n ||
      m.weights.size() != n)
    return Status::Error("avatar mesh attributes do not all have one entry per vertex");
  if (!m.uvs.empty() && m.uvs.size() != n) return Status::Error("avatar mesh uvs size mismatch");
  if (avatar.skeleton.num_joints() == 0) return Status::Error("avatar has no skeleton");
  if (avatar.skeleton.num_joints() > 65535) return Status::Error("too many joints for u16");
  for (const auto& t : m.triangles)
    for (uint32_t v : t)
      if (v >= n) return Status::Error("triangle index out of range");
  for (const auto& j : m.joints)
    for (uint16_t v : j)
      if (v >= avatar.skeleton.num_joints())
        return Status::Error("vertex joint index out of range");
  return avatar.skeleton.Validate();
}

void ToGltfTrs(const Rigid3d& t, tinygltf::Node* node) {
  node->translation = {t.translation.x(), t.translation.y(), t.translation.z()};
  const Eigen::Quaterniond q = t.rotation.normalized();
  node->rotation = {q.x(), q.y(), q.z(), q.w()};
}

// The mesh's vertex attributes in glTF axes and encodings, as written.
struct GltfVertexArrays {
  std::vector<float> positions, normals, colors, weights;
  std::vector<uint16_t> joints;
  std::vector<double> position_min, position_max;
  std::vector<uint32_t> indices;
};

GltfVertexArrays MakeVertexArrays(const AvatarMesh& m, const Mat3& gltf_from_sfsat) {
  const size_t n = m.positions.size();
  GltfVertexArrays a;
  a.positions.resize(n * 3), a.normals.resize(n * 3), a.colors.resize(n * 3);
  a.weights.resize(n * 4), a.joints.resize(n * 4);
  a.position_min.assign(3, 1e300), a.position_max.assign(3, -1e300);
  for (size_t v = 0; v < n; ++v) {
    const Eigen::Vector3f p = gltf_from_sfsat.cast<float>() * m.positions[v];
    const Eigen::Vector3f nn = gltf_from_sfsat.cast<float>() * m.normals[v];
    for (int c = 0; c < 3; ++c) {
      a.positions[v * 3 + c] = p[c];
      a.normals[v * 3 + c] = nn[c];
      a.colors[v * 3 + c] = static_cast<float>(SrgbToLinear(m.colors[v][c]));
      a.position_min[c] = std::min(a.position_min[c], static_cast<double>(p[c]));
      a.position_max[c] = std::max(a.position_max[c], static_cast<double>(p[c]));
    }
    for (int i = 0; i < kMaxInfluences; ++i) {
      a.joints[v * 4 + i] = m.joints[v][i];
      a.weights[v * 4 + i] = m.weights[v][i];
    }
  }
  a.indices.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles) a.indices.insert(a.indices.end(), t.begin(), t.end());
  return a;
}

// The primitive's accessors and views, in the order POSITION, NORMAL, COLOR_0,
// [TEXCOORD_0], JOINTS_0, WEIGHTS_0, indices.
tinygltf::Primitive AddPrimitive(const AvatarMesh& m, const GltfVertexArrays& a, bool textured,
                                 tinygltf::Model* model) {
  const size_t n = m.positions.size();
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  const int pos_acc = AddFloatAttribute(model, a.positions, TINYGLTF_TYPE_VEC3, n);
  model->accessors[pos_acc].minValues = a.position_min;
  model->accessors[pos_acc].maxValues = a.position_max;
  prim.attributes["POSITION"] = pos_acc;
  prim.attributes["NORMAL"] = AddFloatAttribute(model, a.normals, TINYGLTF_TYPE_VEC3, n);
  prim.attributes["COLOR_0"] = AddFloatAttribute(model, a.colors, TINYGLTF_TYPE_VEC3, n);
  if (textured) {
    std::vector<float> uvs(n * 2);
    for (size_t v = 0; v < n; ++v) {
      uvs[v * 2] = m.uvs[v].x();
      uvs[v * 2 + 1] = m.uvs[v].y();
    }
    prim.attributes["TEXCOORD_0"] = AddFloatAttribute(model, uvs, TINYGLTF_TYPE_VEC2, n);
  }
  prim.attributes["JOINTS_0"] = AddAccessor(
      model, AddView(model, a.joints.data(), a.joints.size() * 2, TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, n);
  prim.attributes["WEIGHTS_0"] = AddFloatAttribute(model, a.weights, TINYGLTF_TYPE_VEC4, n);
  prim.indices = AddAccessor(
      model,
      AddView(model, a.indices.data(), a.indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, a.indices.size());
  return prim;
}

// A white, rough, non-metallic material, with the avatar's texture as a PNG
// when `textured`.
Status AddMaterial(const std::string& path, const AvatarMesh& m, bool textured,
                   tinygltf::Model* model) {
  tinygltf::Material material;
  material.name = "avatar";
  material.pbrMetallicRoughness.baseColorFactor = {1, 1, 1, 1};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 1.0;
  if (textured) {
    cv::Mat texture = m.texture;
    if (texture.type() != CV_8UC3)
      return Status::Error(path + ": cannot write avatar: texture must be CV_8UC3 BGR");
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", texture, png))
      return Status::Error(path + ": cannot write avatar: PNG encoding of the texture failed");
    tinygltf::Image image;
    image.name = "avatar_texture";
    image.mimeType = "image/png";
    image.bufferView = AddView(model, png.data(), png.size(), 0);
    model->images.push_back(image);
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    model->samplers.push_back(sampler);
    tinygltf::Texture tex;
    tex.source = 0;
    tex.sampler = 0;
    model->textures.push_back(tex);
    material.pbrMetallicRoughness.baseColorTexture.index = 0;
    material.pbrMetallicRoughness.baseColorTexture.texCoord = 0;
  }
  model->materials.push_back(material);
  return Status::Ok();
}

// Joint nodes 0..J-1 (the roots carry the axis change), the skin with its
// inverse bind matrices, the mesh node J and the scene.
void AddSkeleton(const Skeleton& skeleton, const std::string& mesh_name,
                 const Rigid3d& gltf_from_sfsat, tinygltf::Model* model) {
  const int num_joints = skeleton.num_joints();
  const std::vector<Rigid3d> world_from_joint = skeleton.WorldFromJointRest();
  tinygltf::Skin skin;
  std::vector<float> ibm(static_cast<size_t>(num_joints) * 16);
  model->nodes.resize(num_joints + 1);
  std::vector<int> roots;
  for (int j = 0; j < num_joints; ++j) {
    const Joint& joint = skeleton.joint(j);
    tinygltf::Node& node = model->nodes[j];
    node.name = joint.name;
    if (joint.parent < 0) {
      ToGltfTrs(gltf_from_sfsat * joint.parent_from_joint_rest, &node);
      roots.push_back(j);
    } else {
      ToGltfTrs(joint.parent_from_joint_rest, &node);
      model->nodes[joint.parent].children.push_back(j);
    }
    skin.joints.push_back(j);
    const Mat4 inverse_bind = (gltf_from_sfsat * world_from_joint[j]).Inverse().ToMatrix();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ibm[j * 16 + c * 4 + r] = static_cast<float>(inverse_bind(r, c));
  }
  skin.inverseBindMatrices =
      AddAccessor(model, AddView(model, ibm.data(), ibm.size() * 4, 0),
                  TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, num_joints);
  skin.skeleton = roots.front();
  skin.name = "skeleton";
  model->skins.push_back(skin);
  tinygltf::Node& mesh_node = model->nodes[num_joints];
  mesh_node.name = mesh_name;
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  tinygltf::Scene scene;
  scene.name = mesh_name;
  scene.nodes = roots;
  scene.nodes.push_back(num_joints);
  model->scenes.push_back(scene);
  model->defaultScene = 0;
}

}  // namespace

Status WriteAvatarGlb(const std::string& path, const Avatar& avatar) {
  {
    const Status s = CheckAvatarForWriting(avatar);
    if (!s.ok()) return Status::Error(path + ": cannot write avatar: " + s.message());
  }
  const AvatarMesh& m = avatar.mesh;
  const Mat3 gltf_from_sfsat = SfsatFromGltf().transpose();
  const Rigid3d gltf_from_sfsat_rigid(Eigen::Quaterniond(gltf_from_sfsat), Vec3::Zero());

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "sfsat";
  model.buffers.resize(1);

  const bool textured = !m.uvs.empty() && !m.texture.empty();
  tinygltf::Primitive prim =
      AddPrimitive(m, MakeVertexArrays(m, gltf_from_sfsat), textured, &model);
  SFSAT_RETURN_IF_ERROR(AddMaterial(path, m, textured, &model));
  prim.material = 0;
  tinygltf::Mesh mesh;
  mesh.name = avatar.name.empty() ? "avatar" : avatar.name;
  mesh.primitives.push_back(prim);
  model.meshes.push_back(mesh);
  AddSkeleton(avatar.skeleton, mesh.name, gltf_from_sfsat_rigid, &model);

  // The whole file is built in memory and written through a temporary file and a
  // rename, so a failed or short write (a full disk) is an error and never leaves
  // a truncated .glb under the target name.
  if (IsDirectory(path)) {
    return Status::Error(path + ": is a directory, expected the path of the .glb file to write");
  }
  tinygltf::TinyGLTF writer;
  std::ostringstream bytes;
  bool ok = false;
  try {
    ok = writer.WriteGltfSceneToStream(&model, bytes, /*prettyPrint=*/false,
                                       /*writeBinary=*/true);
  } catch (const std::exception& e) {
    return Status::Error(path + ": cannot write glTF: " + e.what());
  }
  if (!ok || !bytes) return Status::Error(path + ": cannot serialise the glTF binary");
  return WriteTextFileAtomically(path, bytes.str());
}

}  // namespace sfsat
