#include "renderer/avatar/gltf_io.h"

#include <tiny_gltf.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "core/geometry/rotation.h"

namespace sfsat {
namespace {

using Mat4 = Eigen::Matrix4d;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// sfsat_from_gltf: glTF (x, y, z) -> sfsat (x, -z, y).
Mat3 SfsatFromGltf() {
  Mat3 c;
  c << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return c;
}

double SrgbToLinear(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double LinearToSrgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

std::string Str(int64_t v) { return std::to_string(v); }
std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// ---------------------------------------------------------------------------
// Writer.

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

// ---------------------------------------------------------------------------
// Loader helpers.

// Decodes embedded or external images with OpenCV; pixels are stored as 8-bit
// BGR (this loader's own convention, used only below).
bool DecodeImageWithOpenCv(tinygltf::Image* image, const int image_index, std::string* err,
                           std::string* warn, int, int, const unsigned char* bytes, int size,
                           void*) {
  cv::Mat decoded;
  if (size > 0) {
    const cv::Mat raw(1, size, CV_8UC1, const_cast<unsigned char*>(bytes));
    decoded = cv::imdecode(raw, cv::IMREAD_COLOR);
  }
  if (decoded.empty()) {
    if (warn) *warn += "image " + Str(image_index) + ": cannot decode; ignored\n";
    image->width = image->height = 0;
    image->image.clear();
    return true;
  }
  image->width = decoded.cols;
  image->height = decoded.rows;
  image->component = 3;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  const cv::Mat continuous = decoded.isContinuous() ? decoded : decoded.clone();
  image->image.assign(continuous.data, continuous.data + continuous.total() * 3);
  return true;
}

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, std::string file)
      : model_(model), file_(std::move(file)) {}

  Status Error(const std::string& where, const std::string& what) const {
    return Status::Error(file_ + ": " + where + ": " + what);
  }

  // Reads an accessor as doubles, `components` per element (normalized integer
  // types mapped to [0, 1] / [-1, 1], other integers as their value).
  Status Read(int accessor_index, const std::string& where, std::vector<double>* out,
              int* components) const {
    if (accessor_index < 0 || accessor_index >= static_cast<int>(model_.accessors.size()))
      return Error(where, "accessor " + Str(accessor_index) + " does not exist");
    const tinygltf::Accessor& a = model_.accessors[accessor_index];
    const std::string w = where + " (accessor " + Str(accessor_index) + ")";
    const int nc = tinygltf::GetNumComponentsInType(a.type);
    const int cs = tinygltf::GetComponentSizeInBytes(a.componentType);
    if (nc <= 0 || cs <= 0) return Error(w, "unsupported type or componentType");
    *components = nc;
    out->assign(a.count * nc, 0.0);
    if (a.bufferView >= 0) {
      if (a.bufferView >= static_cast<int>(model_.bufferViews.size()))
        return Error(w, "bufferView " + Str(a.bufferView) + " does not exist");
      const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
      if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
        return Error(w, "buffer " + Str(view.buffer) + " does not exist");
      const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
      const size_t stride = view.byteStride > 0 ? view.byteStride : static_cast<size_t>(nc * cs);
      const size_t start = view.byteOffset + a.byteOffset;
      if (a.count > 0) {
        const size_t end = start + stride * (a.count - 1) + nc * cs;
        if (end > view.byteOffset + view.byteLength || end > data.size())
          return Error(w, "data runs past the end of its bufferView/buffer");
      }
      for (size_t i = 0; i < a.count; ++i) {
        const unsigned char* p = data.data() + start + i * stride;
        for (int c = 0; c < nc; ++c) (*out)[i * nc + c] = Component(p + c * cs, a);
      }
    }
    if (a.sparse.isSparse) {
      std::vector<double> indices, values;
      int ic = 0, vc = 0;
      SFSAT_RETURN_IF_ERROR(ReadRaw(a.sparse.indices.bufferView, a.sparse.indices.byteOffset,
                                    a.sparse.indices.componentType, 1, a.sparse.count, false,
                                    w + " sparse indices", &indices));
      SFSAT_RETURN_IF_ERROR(ReadRaw(a.sparse.values.bufferView, a.sparse.values.byteOffset,
                                    a.componentType, nc, a.sparse.count, a.normalized,
                                    w + " sparse values", &values));
      (void)ic;
      (void)vc;
      for (int i = 0; i < a.sparse.count; ++i) {
        const size_t target = static_cast<size_t>(indices[i]);
        if (target >= a.count) return Error(w, "sparse index out of range");
        for (int c = 0; c < nc; ++c) (*out)[target * nc + c] = values[i * nc + c];
      }
    }
    return Status::Ok();
  }

  const tinygltf::Model& model() const { return model_; }
  const std::string& file() const { return file_; }

 private:
  static double Component(const unsigned char* p, const tinygltf::Accessor& a) {
    return ComponentOf(p, a.componentType, a.normalized);
  }
  static double ComponentOf(const unsigned char* p, int type, bool normalized) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_DOUBLE: {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? p[0] / 255.0 : p[0];
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const int8_t v = static_cast<int8_t>(p[0]);
        return normalized ? std::max(v / 127.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return normalized ? v / 4294967295.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_INT: {
        int32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
    }
    return 0.0;
  }
  Status ReadRaw(int view_index, size_t offset, int type, int nc, int count, bool normalized,
                 const std::string& w, std::vector<double>* out) const {
    const int cs = tinygltf::GetComponentSizeInBytes(type);
    if (cs <= 0) return Error(w, "unsupported componentType");
    if (view_index < 0 || view_index >= static_cast<int>(model_.bufferViews.size()))
      return Error(w, "bufferView " + Str(view_index) + " does not exist");
    const tinygltf::BufferView& view = model_.bufferViews[view_index];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
      return Error(w, "buffer does not exist");
    const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
    const size_t start = view.byteOffset + offset;
    const size_t end = start + static_cast<size_t>(count) * nc * cs;
    if (end > data.size() || end > view.byteOffset + view.byteLength)
      return Error(w, "data runs past the end of its bufferView/buffer");
    out->resize(static_cast<size_t>(count) * nc);
    for (size_t i = 0; i < out->size(); ++i)
      (*out)[i] = ComponentOf(data.data() + start + i * cs, type, normalized);
    return Status::Ok();
  }

  const tinygltf::Model& model_;
  std::string file_;
};

Mat4 NodeLocalMatrix(const tinygltf::Node& node) {
  Mat4 m = Mat4::Identity();
  if (node.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[c * 4 + r];
    return m;
  }
  Mat4 t = Mat4::Identity(), r = Mat4::Identity(), s = Mat4::Identity();
  if (node.translation.size() == 3)
    t.block<3, 1>(0, 3) = Vec3(node.translation[0], node.translation[1], node.translation[2]);
  if (node.rotation.size() == 4) {
    Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (q.norm() > 1e-12) r.block<3, 3>(0, 0) = q.normalized().toRotationMatrix();
  }
  if (node.scale.size() == 3)
    s.diagonal().head<3>() = Vec3(node.scale[0], node.scale[1], node.scale[2]);
  return t * r * s;
}

// Nearest rotation to the 3x3 block (scale and shear removed).
Mat3 PolarRotation(const Mat3& m) {
  Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

struct SampledTexture {
  const tinygltf::Image* image = nullptr;  // BGR 8-bit (DecodeImageWithOpenCv)
  Eigen::Vector3d Sample(double u, double v) const {
    const int w = image->width, h = image->height;
    const double x = (u - std::floor(u)) * w - 0.5, y = (v - std::floor(v)) * h - 0.5;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const int xi = ((x0 + dx) % w + w) % w, yi = ((y0 + dy) % h + h) % h;
        const unsigned char* p = &image->image[(static_cast<size_t>(yi) * w + xi) * 3];
        const double wgt = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
        rgb += wgt * Eigen::Vector3d(p[2], p[1], p[0]) / 255.0;
      }
    return rgb;
  }
};

// Triangle vertex indices of a primitive (triangles, strips and fans).
Status PrimitiveTriangles(const GltfReader& reader, const tinygltf::Primitive& prim,
                          size_t num_vertices, const std::string& where,
                          std::vector<std::array<uint32_t, 3>>* triangles) {
  std::vector<uint32_t> idx;
  if (prim.indices >= 0) {
    std::vector<double> raw;
    int nc = 0;
    SFSAT_RETURN_IF_ERROR(reader.Read(prim.indices, where + ": indices", &raw, &nc));
    if (nc != 1) return reader.Error(where, "indices: expected SCALAR");
    idx.resize(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] < 0 || raw[i] >= num_vertices)
        return reader.Error(
            where, "index " + Num(raw[i]) + " out of range (" + Str(num_vertices) + " vertices)");
      idx[i] = static_cast<uint32_t>(raw[i]);
    }
  } else {
    idx.resize(num_vertices);
    for (size_t i = 0; i < num_vertices; ++i) idx[i] = static_cast<uint32_t>(i);
  }
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (size_t i = 0; i + 2 < idx.size(); i += 3)
      triangles->push_back({idx[i], idx[i + 1], idx[i + 2]});
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 0; i + 2 < idx.size(); ++i) {
      if (i % 2 == 0)
        triangles->push_back({idx[i], idx[i + 1], idx[i + 2]});
      else
        triangles->push_back({idx[i + 1], idx[i], idx[i + 2]});
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 1; i + 1 < idx.size(); ++i) triangles->push_back({idx[0], idx[i], idx[i + 1]});
  }
  return Status::Ok();
}

}  // namespace

// ---------------------------------------------------------------------------

Status WriteAvatarGlb(const std::string& path, const Avatar& avatar) {
  {
    const Status s = CheckAvatarForWriting(avatar);
    if (!s.ok()) return Status::Error(path + ": cannot write avatar: " + s.message());
  }
  const AvatarMesh& m = avatar.mesh;
  const Skeleton& skeleton = avatar.skeleton;
  const size_t n = m.positions.size();
  const Mat3 gltf_from_sfsat = SfsatFromGltf().transpose();
  const Rigid3d gltf_from_sfsat_rigid(Eigen::Quaterniond(gltf_from_sfsat), Vec3::Zero());

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "sfsat";
  model.buffers.resize(1);

  std::vector<float> positions(n * 3), normals(n * 3), colors(n * 3), weights(n * 4);
  std::vector<uint16_t> joints(n * 4);
  std::vector<double> pmin(3, 1e300), pmax(3, -1e300);
  for (size_t v = 0; v < n; ++v) {
    const Eigen::Vector3f p = gltf_from_sfsat.cast<float>() * m.positions[v];
    const Eigen::Vector3f nn = gltf_from_sfsat.cast<float>() * m.normals[v];
    for (int c = 0; c < 3; ++c) {
      positions[v * 3 + c] = p[c];
      normals[v * 3 + c] = nn[c];
      colors[v * 3 + c] = static_cast<float>(SrgbToLinear(m.colors[v][c]));
      pmin[c] = std::min(pmin[c], static_cast<double>(p[c]));
      pmax[c] = std::max(pmax[c], static_cast<double>(p[c]));
    }
    for (int i = 0; i < kMaxInfluences; ++i) {
      joints[v * 4 + i] = m.joints[v][i];
      weights[v * 4 + i] = m.weights[v][i];
    }
  }
  std::vector<uint32_t> indices;
  indices.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles) indices.insert(indices.end(), t.begin(), t.end());

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  const int pos_acc = AddAccessor(
      &model, AddView(&model, positions.data(), positions.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  model.accessors[pos_acc].minValues = pmin;
  model.accessors[pos_acc].maxValues = pmax;
  prim.attributes["POSITION"] = pos_acc;
  prim.attributes["NORMAL"] = AddAccessor(
      &model, AddView(&model, normals.data(), normals.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  prim.attributes["COLOR_0"] = AddAccessor(
      &model, AddView(&model, colors.data(), colors.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  const bool textured = !m.uvs.empty() && !m.texture.empty();
  if (textured) {
    std::vector<float> uvs(n * 2);
    for (size_t v = 0; v < n; ++v) {
      uvs[v * 2] = m.uvs[v].x();
      uvs[v * 2 + 1] = m.uvs[v].y();
    }
    prim.attributes["TEXCOORD_0"] = AddAccessor(
        &model, AddView(&model, uvs.data(), uvs.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
        TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n);
  }
  prim.attributes["JOINTS_0"] = AddAccessor(
      &model, AddView(&model, joints.data(), joints.size() * 2, TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, n);
  prim.attributes["WEIGHTS_0"] = AddAccessor(
      &model, AddView(&model, weights.data(), weights.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n);
  prim.indices = AddAccessor(
      &model,
      AddView(&model, indices.data(), indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indices.size());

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
    image.bufferView = AddView(&model, png.data(), png.size(), 0);
    model.images.push_back(image);
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    model.samplers.push_back(sampler);
    tinygltf::Texture tex;
    tex.source = 0;
    tex.sampler = 0;
    model.textures.push_back(tex);
    material.pbrMetallicRoughness.baseColorTexture.index = 0;
    material.pbrMetallicRoughness.baseColorTexture.texCoord = 0;
  }
  model.materials.push_back(material);
  prim.material = 0;
  tinygltf::Mesh mesh;
  mesh.name = avatar.name.empty() ? "avatar" : avatar.name;
  mesh.primitives.push_back(prim);
  model.meshes.push_back(mesh);

  // Joint nodes 0..J-1, then the mesh node.
  const int num_joints = skeleton.num_joints();
  const std::vector<Rigid3d> world_from_joint = skeleton.WorldFromJointRest();
  tinygltf::Skin skin;
  std::vector<float> ibm(static_cast<size_t>(num_joints) * 16);
  model.nodes.resize(num_joints + 1);
  std::vector<int> roots;
  for (int j = 0; j < num_joints; ++j) {
    const Joint& joint = skeleton.joint(j);
    tinygltf::Node& node = model.nodes[j];
    node.name = joint.name;
    if (joint.parent < 0) {
      ToGltfTrs(gltf_from_sfsat_rigid * joint.parent_from_joint_rest, &node);
      roots.push_back(j);
    } else {
      ToGltfTrs(joint.parent_from_joint_rest, &node);
      model.nodes[joint.parent].children.push_back(j);
    }
    skin.joints.push_back(j);
    const Mat4 inverse_bind = (gltf_from_sfsat_rigid * world_from_joint[j]).Inverse().ToMatrix();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ibm[j * 16 + c * 4 + r] = static_cast<float>(inverse_bind(r, c));
  }
  skin.inverseBindMatrices =
      AddAccessor(&model, AddView(&model, ibm.data(), ibm.size() * 4, 0),
                  TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, num_joints);
  skin.skeleton = roots.front();
  skin.name = "skeleton";
  model.skins.push_back(skin);
  tinygltf::Node& mesh_node = model.nodes[num_joints];
  mesh_node.name = mesh.name;
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  tinygltf::Scene scene;
  scene.name = mesh.name;
  scene.nodes = roots;
  scene.nodes.push_back(num_joints);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  bool ok = false;
  try {
    ok = writer.WriteGltfSceneToFile(&model, path, /*embedImages=*/true, /*embedBuffers=*/true,
                                     /*prettyPrint=*/false, /*writeBinary=*/true);
  } catch (const std::exception& e) {
    return Status::Error(path + ": cannot write glTF: " + e.what());
  }
  if (!ok) return Status::Error(path + ": cannot write glTF (is the folder writable?)");
  return Status::Ok();
}

Status GltfLoadOptions::Check() const {
  if (!(unit_scale_m > 0 && std::isfinite(unit_scale_m)))
    return Status::Error("glTF load options: field 'unit_scale_m' must be > 0");
  if (!(target_height_m >= 0 && std::isfinite(target_height_m)))
    return Status::Error("glTF load options: field 'target_height_m' must be >= 0 (0 = keep)");
  return Status::Ok();
}

StatusOr<Avatar> LoadGltfAvatar(const std::string& path, const RoleMap* roles,
                                const GltfLoadOptions& options,
                                std::vector<std::string>* warnings) {
  SFSAT_RETURN_IF_ERROR(options.Check());
  const std::string& file = path;
  const auto warn = [&](const std::string& w) {
    if (warnings) warnings->push_back(file + ": " + w);
  };
  if (!std::filesystem::is_regular_file(path)) return Status::Error(file + ": no such file");
  bool binary = false;
  {
    std::ifstream in(path, std::ios::binary);
    char magic[4] = {0, 0, 0, 0};
    in.read(magic, 4);
    binary = in.gcount() == 4 && std::memcmp(magic, "glTF", 4) == 0;
  }
  tinygltf::Model model;
  {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&DecodeImageWithOpenCv, nullptr);
    std::string err, warn_text;
    bool ok = false;
    try {
      ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn_text, path)
                  : loader.LoadASCIIFromFile(&model, &err, &warn_text, path);
    } catch (const std::exception& e) {
      err = e.what();
      ok = false;
    }
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    if (!ok)
      return Status::Error(file + ": not a valid glTF 2.0 file" +
                           (binary ? " (binary .glb)" : " (JSON .gltf)") + ": " +
                           (err.empty() ? "parse failed" : err));
    if (!warn_text.empty()) warn(warn_text);
  }
  const GltfReader reader(model, file);
  const int num_nodes = static_cast<int>(model.nodes.size());
  if (model.skins.empty())
    return Status::Error(
        file + ": no skin: the avatar loader needs a skinned mesh (glTF 'skins' is empty)");

  // Node hierarchy.
  std::vector<int> parent(num_nodes, -1);
  for (int n = 0; n < num_nodes; ++n) {
    for (int c : model.nodes[n].children) {
      if (c < 0 || c >= num_nodes)
        return reader.Error("node " + Str(n), "child " + Str(c) + " does not exist");
      if (parent[c] >= 0)
        return reader.Error("node " + Str(c),
                            "has two parents (" + Str(parent[c]) + ", " + Str(n) + ")");
      parent[c] = n;
    }
  }
  std::vector<Mat4> world(num_nodes);
  {
    std::vector<int> state(num_nodes, 0);  // 0 todo, 1 in progress, 2 done
    std::function<Status(int)> visit = [&](int n) -> Status {
      if (state[n] == 2) return Status::Ok();
      if (state[n] == 1) return reader.Error("node " + Str(n), "is its own ancestor (cycle)");
      state[n] = 1;
      Mat4 parent_world = Mat4::Identity();
      if (parent[n] >= 0) {
        SFSAT_RETURN_IF_ERROR(visit(parent[n]));
        parent_world = world[parent[n]];
      }
      world[n] = parent_world * NodeLocalMatrix(model.nodes[n]);
      state[n] = 2;
      return Status::Ok();
    };
    for (int n = 0; n < num_nodes; ++n) SFSAT_RETURN_IF_ERROR(visit(n));
  }
  // Nodes of the scene.
  std::vector<int> scene_roots;
  if (!model.scenes.empty()) {
    const int s =
        model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size())
            ? model.defaultScene
            : 0;
    for (int r : model.scenes[s].nodes) {
      if (r < 0 || r >= num_nodes)
        return reader.Error("scene " + Str(s), "node " + Str(r) + " does not exist");
      scene_roots.push_back(r);
    }
  } else {
    for (int n = 0; n < num_nodes; ++n)
      if (parent[n] < 0) scene_roots.push_back(n);
  }
  std::vector<int> scene_nodes;  // depth-first, parents first
  {
    std::vector<int> stack(scene_roots.rbegin(), scene_roots.rend());
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      scene_nodes.push_back(n);
      const auto& ch = model.nodes[n].children;
      for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
    }
  }

  // Skins used by mesh nodes of the scene; their joints form the skeleton.
  std::set<int> used_skins;
  for (int n : scene_nodes) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.mesh >= 0 && node.skin >= 0) {
      if (node.skin >= static_cast<int>(model.skins.size()))
        return reader.Error("node " + Str(n), "skin " + Str(node.skin) + " does not exist");
      used_skins.insert(node.skin);
    }
  }
  if (used_skins.empty())
    return Status::Error(file +
                         ": no skinned mesh: no node of the scene has both 'mesh' and 'skin'");
  std::vector<bool> in_skeleton(num_nodes, false);
  for (int s : used_skins) {
    if (model.skins[s].joints.empty()) return reader.Error("skin " + Str(s), "has no joints");
    for (int j : model.skins[s].joints) {
      if (j < 0 || j >= num_nodes)
        return reader.Error("skin " + Str(s), "joint node " + Str(j) + " does not exist");
      in_skeleton[j] = true;
    }
  }
  // Needed ancestors: nodes between a joint and its nearest joint ancestor.
  for (int n = 0; n < num_nodes; ++n) {
    if (!in_skeleton[n]) continue;
    std::vector<int> path;
    int a = parent[n];
    while (a >= 0 && !in_skeleton[a]) {
      path.push_back(a);
      a = parent[a];
    }
    if (a >= 0)
      for (int p : path) in_skeleton[p] = true;
  }
  std::vector<int> tops;  // joints without a joint ancestor
  for (int n = 0; n < num_nodes; ++n) {
    if (!in_skeleton[n]) continue;
    int a = parent[n];
    while (a >= 0 && !in_skeleton[a]) a = parent[a];
    if (a < 0) tops.push_back(n);
  }
  bool synthetic_root = false;
  if (tops.size() > 1) {
    // Join the trees at their lowest common ancestor, else under a synthetic root.
    std::vector<int> chain;
    for (int a = tops[0]; a >= 0; a = parent[a]) chain.push_back(a);
    int lca = -1;
    for (int c : chain) {
      bool common = true;
      for (size_t t = 1; t < tops.size() && common; ++t) {
        bool found = false;
        for (int a = tops[t]; a >= 0; a = parent[a])
          if (a == c) found = true;
        common = found;
      }
      if (common) {
        lca = c;
        break;
      }
    }
    if (lca >= 0) {
      for (int t : tops)
        for (int a = t; a != lca; a = parent[a]) in_skeleton[a] = true;
      in_skeleton[lca] = true;
    } else {
      synthetic_root = true;
      warn("skin joints form several trees; added a joint 'skeleton_root' at the origin");
    }
  }
  // Parents-first order: depth-first over all nodes from the roots.
  std::vector<int> order;
  {
    std::vector<int> stack;
    for (int n = num_nodes - 1; n >= 0; --n)
      if (parent[n] < 0) stack.push_back(n);
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      if (in_skeleton[n]) order.push_back(n);
      const auto& ch = model.nodes[n].children;
      for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
    }
  }
  const int offset = synthetic_root ? 1 : 0;
  std::vector<int> joint_of_node(num_nodes, -1);
  for (size_t i = 0; i < order.size(); ++i) joint_of_node[order[i]] = static_cast<int>(i) + offset;
  const int num_joints = static_cast<int>(order.size()) + offset;

  // Joint frames in sfsat axes (before placement), scale removed.
  const Mat3 axes = SfsatFromGltf() * options.unit_scale_m;
  std::vector<Rigid3d> world_from_joint(num_joints);
  std::vector<Joint> joints(num_joints);
  std::set<std::string> names;
  if (synthetic_root) {
    joints[0].name = "skeleton_root";
    names.insert(joints[0].name);
  }
  for (size_t i = 0; i < order.size(); ++i) {
    const int n = order[i];
    const int j = static_cast<int>(i) + offset;
    const Mat4& w = world[n];
    const Mat3 r = PolarRotation(SfsatFromGltf() * w.block<3, 3>(0, 0));
    world_from_joint[j] = Rigid3d(Eigen::Quaterniond(r).normalized(), axes * w.block<3, 1>(0, 3));
    std::string name = model.nodes[n].name.empty() ? "node_" + Str(n) : model.nodes[n].name;
    if (names.count(name)) {
      warn("joint name '" + name + "' is used twice; node " + Str(n) + " renamed");
      name += "_node" + Str(n);
    }
    names.insert(name);
    joints[j].name = name;
    int a = parent[n];
    while (a >= 0 && joint_of_node[a] < 0) a = parent[a];
    joints[j].parent = a >= 0 ? joint_of_node[a] : (synthetic_root ? 0 : -1);
  }

  // Mesh.
  Avatar avatar;
  avatar.name = std::filesystem::path(path).stem().string();
  AvatarMesh& mesh = avatar.mesh;
  struct PrimitiveTexture {
    int image = -1;
    size_t first_vertex = 0, end_vertex = 0;
    std::vector<Eigen::Vector2f> uvs;
  };
  std::vector<PrimitiveTexture> textured;
  bool all_textured = true;
  bool any_mesh = false;
  for (int n : scene_nodes) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.mesh < 0) continue;
    if (node.mesh >= static_cast<int>(model.meshes.size()))
      return reader.Error("node " + Str(n), "mesh " + Str(node.mesh) + " does not exist");
    const tinygltf::Mesh& gm = model.meshes[node.mesh];
    const bool skinned = node.skin >= 0;
    // Skin data: matrices world_from_joint * IBM (glTF space) and joint indices.
    std::vector<Mat4> skin_matrix;
    std::vector<int> skin_joint;
    if (skinned) {
      const tinygltf::Skin& skin = model.skins[node.skin];
      std::vector<double> ibm;
      int nc = 0;
      if (skin.inverseBindMatrices >= 0) {
        SFSAT_RETURN_IF_ERROR(reader.Read(skin.inverseBindMatrices,
                                          "skin " + Str(node.skin) + ": inverseBindMatrices", &ibm,
                                          &nc));
        if (nc != 16 || ibm.size() / 16 < skin.joints.size())
          return reader.Error("skin " + Str(node.skin),
                              "inverseBindMatrices: expected one MAT4 per joint");
      }
      for (size_t i = 0; i < skin.joints.size(); ++i) {
        Mat4 b = Mat4::Identity();
        if (!ibm.empty())
          for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) b(r, c) = ibm[i * 16 + c * 4 + r];
        skin_matrix.push_back(world[skin.joints[i]] * b);
        skin_joint.push_back(joint_of_node[skin.joints[i]]);
      }
    }
    int rigid_joint = 0;  // nearest ancestor-or-self joint of an unskinned node
    for (int a = n; a >= 0; a = parent[a])
      if (joint_of_node[a] >= 0) {
        rigid_joint = joint_of_node[a];
        break;
      }
    if (!gm.weights.empty() || std::any_of(gm.primitives.begin(), gm.primitives.end(),
                                           [](const auto& p) { return !p.targets.empty(); }))
      warn("mesh " + Str(node.mesh) + ": morph targets ignored");

    for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = gm.primitives[pi];
      const std::string where = "mesh " + Str(node.mesh) + " primitive " + Str(pi);
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        warn(where + ": mode " + Str(mode) + " (points/lines) skipped");
        continue;
      }
      const auto attr = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      if (attr("POSITION") < 0) return reader.Error(where, "no POSITION attribute");
      std::vector<double> pos, nor, col, uv, j0, w0, j1, w1;
      int nc = 0;
      SFSAT_RETURN_IF_ERROR(reader.Read(attr("POSITION"), where + ": POSITION", &pos, &nc));
      if (nc != 3) return reader.Error(where, "POSITION: expected VEC3");
      const size_t count = pos.size() / 3;
      if (attr("NORMAL") >= 0) {
        SFSAT_RETURN_IF_ERROR(reader.Read(attr("NORMAL"), where + ": NORMAL", &nor, &nc));
        if (nc != 3 || nor.size() != count * 3)
          return reader.Error(where, "NORMAL: expected one VEC3 per vertex");
      }
      int color_components = 0;
      if (attr("COLOR_0") >= 0) {
        SFSAT_RETURN_IF_ERROR(
            reader.Read(attr("COLOR_0"), where + ": COLOR_0", &col, &color_components));
        if ((color_components != 3 && color_components != 4) ||
            col.size() != count * color_components)
          return reader.Error(where, "COLOR_0: expected one VEC3 or VEC4 per vertex");
      }
      if (skinned) {
        if (attr("JOINTS_0") < 0)
          return reader.Error(where, "no JOINTS_0 attribute (node " + Str(n) + " has a skin)");
        if (attr("WEIGHTS_0") < 0)
          return reader.Error(where, "no WEIGHTS_0 attribute (node " + Str(n) + " has a skin)");
        SFSAT_RETURN_IF_ERROR(reader.Read(attr("JOINTS_0"), where + ": JOINTS_0", &j0, &nc));
        if (nc != 4 || j0.size() != count * 4)
          return reader.Error(where, "JOINTS_0: expected one VEC4 per vertex");
        SFSAT_RETURN_IF_ERROR(reader.Read(attr("WEIGHTS_0"), where + ": WEIGHTS_0", &w0, &nc));
        if (nc != 4 || w0.size() != count * 4)
          return reader.Error(where, "WEIGHTS_0: expected one VEC4 per vertex");
        if (attr("JOINTS_1") >= 0 && attr("WEIGHTS_1") >= 0) {
          SFSAT_RETURN_IF_ERROR(reader.Read(attr("JOINTS_1"), where + ": JOINTS_1", &j1, &nc));
          if (nc != 4 || j1.size() != count * 4)
            return reader.Error(where, "JOINTS_1: expected one VEC4 per vertex");
          SFSAT_RETURN_IF_ERROR(reader.Read(attr("WEIGHTS_1"), where + ": WEIGHTS_1", &w1, &nc));
          if (nc != 4 || w1.size() != count * 4)
            return reader.Error(where, "WEIGHTS_1: expected one VEC4 per vertex");
        }
      }
      // Material.
      Eigen::Vector4d factor(1, 1, 1, 1);
      int image = -1, texcoord = 0;
      if (prim.material >= 0) {
        if (prim.material >= static_cast<int>(model.materials.size()))
          return reader.Error(where, "material " + Str(prim.material) + " does not exist");
        const auto& pbr = model.materials[prim.material].pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() == 4)
          factor = Eigen::Vector4d(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                   pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
        const int tex = pbr.baseColorTexture.index;
        if (tex >= 0) {
          if (tex >= static_cast<int>(model.textures.size()))
            return reader.Error(where, "texture " + Str(tex) + " does not exist");
          const int src = model.textures[tex].source;
          if (src >= 0 && src < static_cast<int>(model.images.size()) &&
              model.images[src].width > 0 && !model.images[src].image.empty()) {
            image = src;
            texcoord = pbr.baseColorTexture.texCoord;
          } else {
            warn(where + ": base color texture " + Str(tex) + " has no decodable image; ignored");
          }
        }
      }
      if (image >= 0) {
        const std::string uv_name = "TEXCOORD_" + Str(texcoord);
        if (attr(uv_name.c_str()) < 0) {
          warn(where + ": textured but no " + uv_name + "; texture ignored");
          image = -1;
        } else {
          SFSAT_RETURN_IF_ERROR(
              reader.Read(attr(uv_name.c_str()), where + ": " + uv_name, &uv, &nc));
          if (nc != 2 || uv.size() != count * 2)
            return reader.Error(where, uv_name + ": expected one VEC2 per vertex");
        }
      }

      const size_t base = mesh.positions.size();
      const Mat4& node_world = world[n];
      const Mat3 node_normal = node_world.block<3, 3>(0, 0).inverse().transpose();
      const bool mirrored = !skinned && node_world.block<3, 3>(0, 0).determinant() < 0;
      for (size_t v = 0; v < count; ++v) {
        const Eigen::Vector4d p(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2], 1.0);
        Eigen::Vector4d pw;
        Vec3 nw = Vec3::Zero();
        const bool has_normal = !nor.empty();
        const Vec3 nl =
            has_normal ? Vec3(nor[v * 3], nor[v * 3 + 1], nor[v * 3 + 2]) : Vec3::Zero();
        std::array<uint16_t, kMaxInfluences> vj{};
        std::array<float, kMaxInfluences> vw{};
        if (skinned) {
          std::vector<std::pair<double, int>> influences;  // weight, local joint
          for (int set = 0; set < 2; ++set) {
            const std::vector<double>& js = set == 0 ? j0 : j1;
            const std::vector<double>& ws = set == 0 ? w0 : w1;
            if (js.empty()) continue;
            for (int i = 0; i < 4; ++i) {
              const double wgt = ws[v * 4 + i];
              if (!(wgt > 0)) continue;
              const double local_value = js[v * 4 + i];
              if (!(local_value >= 0 && local_value < static_cast<double>(skin_matrix.size())))
                return reader.Error(where, "JOINTS_" + Str(set) + " value " + Num(local_value) +
                                               " at vertex " + Str(v) + " out of range (skin has " +
                                               Str(skin_matrix.size()) + " joints)");
              const int local = static_cast<int>(local_value);
              influences.emplace_back(wgt, local);
            }
          }
          double sum = 0;
          for (const auto& e : influences) sum += e.first;
          Mat4 blend = Mat4::Zero();
          if (sum <= 0) {
            blend = node_world;  // no weights: treat as rigid on the nearest joint
            vj[0] = static_cast<uint16_t>(rigid_joint);
            vw[0] = 1.0f;
          } else {
            for (const auto& e : influences) blend += (e.first / sum) * skin_matrix[e.second];
            // Keep the file's order unless there are more than 4 influences.
            if (influences.size() > static_cast<size_t>(kMaxInfluences))
              std::stable_sort(influences.begin(), influences.end(),
                               [](const auto& a, const auto& b) { return a.first > b.first; });
            const size_t keep = std::min<size_t>(influences.size(), kMaxInfluences);
            double keep_sum = 0;
            for (size_t i = 0; i < keep; ++i) keep_sum += influences[i].first;
            float fsum = 0;
            for (size_t i = 0; i < keep; ++i) {
              vj[i] = static_cast<uint16_t>(skin_joint[influences[i].second]);
              vw[i] = static_cast<float>(influences[i].first / keep_sum);
              fsum += vw[i];
            }
            vw[0] += 1.0f - fsum;
          }
          pw = blend * p;
          if (has_normal) nw = blend.block<3, 3>(0, 0).inverse().transpose() * nl;
        } else {
          pw = node_world * p;
          if (has_normal) nw = node_normal * nl;
          vj[0] = static_cast<uint16_t>(rigid_joint);
          vw[0] = 1.0f;
        }
        mesh.positions.push_back((axes * pw.head<3>()).cast<float>());
        mesh.normals.push_back(
            has_normal && nw.norm() > 1e-12
                ? Eigen::Vector3f((SfsatFromGltf() * nw.normalized()).cast<float>())
                : Eigen::Vector3f::Zero());
        Eigen::Vector3d c = factor.head<3>();
        if (!col.empty())
          for (int k = 0; k < 3; ++k) c[k] *= col[v * color_components + k];
        mesh.colors.push_back(
            Eigen::Vector3f(LinearToSrgb(c.x()), LinearToSrgb(c.y()), LinearToSrgb(c.z())));
        mesh.joints.push_back(vj);
        mesh.weights.push_back(vw);
      }
      std::vector<std::array<uint32_t, 3>> tris;
      SFSAT_RETURN_IF_ERROR(PrimitiveTriangles(reader, prim, count, where, &tris));
      for (auto t : tris) {
        if (mirrored) std::swap(t[1], t[2]);
        mesh.triangles.push_back({static_cast<uint32_t>(t[0] + base),
                                  static_cast<uint32_t>(t[1] + base),
                                  static_cast<uint32_t>(t[2] + base)});
      }
      // Normals the file does not give: area-weighted from the triangles.
      if (nor.empty()) {
        for (const auto& t : tris) {
          const Eigen::Vector3f a = mesh.positions[base + t[0]], b = mesh.positions[base + t[1]],
                                c = mesh.positions[base + t[2]];
          Eigen::Vector3f fn = (b - a).cross(c - a);
          if (mirrored) fn = -fn;
          for (uint32_t k : t) mesh.normals[base + k] += fn;
        }
        for (size_t v = base; v < mesh.positions.size(); ++v)
          if (mesh.normals[v].norm() > 0) mesh.normals[v].normalize();
      }
      PrimitiveTexture pt;
      pt.image = image;
      pt.first_vertex = base;
      pt.end_vertex = mesh.positions.size();
      if (image >= 0)
        for (size_t v = 0; v < count; ++v)
          pt.uvs.emplace_back(static_cast<float>(uv[v * 2]), static_cast<float>(uv[v * 2 + 1]));
      else
        all_textured = false;
      textured.push_back(std::move(pt));
      any_mesh = true;
    }
  }
  if (!any_mesh || mesh.positions.empty())
    return Status::Error(file + ": no triangle mesh in the scene");

  // Texture: keep one shared image, otherwise bake into vertex colors.
  std::set<int> images;
  for (const auto& t : textured)
    if (t.image >= 0) images.insert(t.image);
  if (!images.empty()) {
    if (all_textured && images.size() == 1) {
      const tinygltf::Image& img = model.images[*images.begin()];
      mesh.texture =
          cv::Mat(img.height, img.width, CV_8UC3, const_cast<unsigned char*>(img.image.data()))
              .clone();
      mesh.uvs.resize(mesh.positions.size());
      for (const auto& t : textured)
        for (size_t v = t.first_vertex; v < t.end_vertex; ++v)
          mesh.uvs[v] = t.uvs[v - t.first_vertex];
    } else {
      warn(
          "several base color textures (or textured and untextured primitives): textures "
          "sampled into vertex colors");
      for (const auto& t : textured) {
        if (t.image < 0) continue;
        SampledTexture sampler{&model.images[t.image]};
        for (size_t v = t.first_vertex; v < t.end_vertex; ++v) {
          const Eigen::Vector2f& uv = t.uvs[v - t.first_vertex];
          const Eigen::Vector3d texel = sampler.Sample(uv.x(), uv.y());
          mesh.colors[v] = (mesh.colors[v].cast<double>().cwiseProduct(texel)).cast<float>();
        }
      }
    }
  }

  // Roles.
  Skeleton skeleton_for_roles(joints);
  if (roles) {
    const Status s = ApplyRoleMap(*roles, &skeleton_for_roles);
    if (!s.ok()) return Status::Error(file + ": " + s.message());
  } else {
    std::set<std::string> used;
    for (Joint& j : skeleton_for_roles.mutable_joints())
      if (IsCanonicalRole(j.name) && used.insert(j.name).second) j.role = j.name;
  }
  joints = skeleton_for_roles.joints();

  // Placement: facing, scale, ground, centre.
  const auto find_role = [&](const std::string& role) {
    for (int j = 0; j < num_joints; ++j)
      if (joints[j].role == role) return j;
    return -1;
  };
  Eigen::Matrix3f rotate = Eigen::Matrix3f::Identity();
  if (options.face_plus_y) {
    Vec3 right_dir = Vec3::Zero();
    for (const char* part : {"shoulder", "hip"}) {
      const int l = find_role(std::string("left_") + part),
                r = find_role(std::string("right_") + part);
      if (l >= 0 && r >= 0)
        right_dir += world_from_joint[r].translation - world_from_joint[l].translation;
    }
    if (right_dir.head<2>().norm() > 1e-9) {
      const int quarter_turns =
          static_cast<int>(std::lround(std::atan2(right_dir.y(), right_dir.x()) / (kPi / 2)));
      const int k = ((quarter_turns % 4) + 4) % 4;  // rotate by -k * 90 deg
      const float c[4] = {1, 0, -1, 0}, s[4] = {0, -1, 0, 1};
      rotate << c[k], -s[k], 0, s[k], c[k], 0, 0, 0, 1;
    }
  }
  if (!rotate.isIdentity()) {
    for (auto& p : mesh.positions) p = rotate * p;
    for (auto& nn : mesh.normals) nn = rotate * nn;
    const Eigen::Quaterniond q(rotate.cast<double>());
    for (auto& w : world_from_joint) w = Rigid3d(q, Vec3::Zero()) * w;
  }
  float z_min = std::numeric_limits<float>::infinity(), z_max = -z_min;
  for (const auto& p : mesh.positions) {
    z_min = std::min(z_min, p.z());
    z_max = std::max(z_max, p.z());
  }
  if (options.target_height_m > 0) {
    if (!(z_max > z_min)) return Status::Error(file + ": mesh has no vertical extent to rescale");
    const double scale = options.target_height_m / (static_cast<double>(z_max) - z_min);
    for (auto& p : mesh.positions) p = (p.cast<double>() * scale).cast<float>();
    for (auto& w : world_from_joint) w.translation *= scale;
    z_min = static_cast<float>(z_min * scale);
  }
  Vec3 shift = Vec3::Zero();
  if (options.place_on_ground) shift.z() = -z_min;
  if (options.centre_xy) {
    int centre = find_role("pelvis");
    if (centre < 0) centre = 0;
    shift.x() = -world_from_joint[centre].translation.x();
    shift.y() = -world_from_joint[centre].translation.y();
  }
  if (!shift.isZero()) {
    for (auto& p : mesh.positions) p = (p.cast<double>() + shift).cast<float>();
    for (auto& w : world_from_joint) w.translation += shift;
  }
  for (int j = 0; j < num_joints; ++j) {
    const int p = joints[j].parent;
    joints[j].parent_from_joint_rest =
        p >= 0 ? world_from_joint[p].Inverse() * world_from_joint[j] : world_from_joint[j];
  }
  avatar.skeleton = Skeleton(std::move(joints));
  {
    const Status s = avatar.skeleton.Validate();
    if (!s.ok()) return Status::Error(file + ": skeleton: " + s.message());
  }
  return avatar;
}

}  // namespace sfsat
