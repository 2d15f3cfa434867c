#include "renderer/avatar/gltf_mesh_reader.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "renderer/avatar/gltf_conventions.h"

namespace sfsat {
namespace {

using Mat4 = Eigen::Matrix4d;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Bilinear, wrapping sampler of a decoded base color image (8-bit BGR, as
// the reader's image loader stores it); returns RGB in [0, 1].
struct SampledTexture {
  const tinygltf::Image* image = nullptr;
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
Status PrimitiveTriangles(const GltfAccessorReader& reader, const tinygltf::Primitive& prim,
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
        return reader.Error(where, "index " + Num(raw[i]) + " out of range (" +
                                       std::to_string(num_vertices) + " vertices)");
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

// A skinned node's skin: per skin joint, world_from_joint * inverse bind
// matrix (glTF space) and the skeleton joint.
struct NodeSkin {
  std::vector<Mat4> matrix;
  std::vector<int> joint;
};

Status ReadNodeSkin(const GltfAccessorReader& reader, const GltfNodeTree& tree,
                    const std::vector<int>& joint_of_node, int skin_index, NodeSkin* out) {
  const tinygltf::Skin& skin = reader.model().skins[skin_index];
  std::vector<double> ibm;
  int nc = 0;
  if (skin.inverseBindMatrices >= 0) {
    SFSAT_RETURN_IF_ERROR(
        reader.Read(skin.inverseBindMatrices,
                    "skin " + std::to_string(skin_index) + ": inverseBindMatrices", &ibm, &nc));
    if (nc != 16 || ibm.size() / 16 < skin.joints.size())
      return reader.Error("skin " + std::to_string(skin_index),
                          "inverseBindMatrices: expected one MAT4 per joint");
  }
  for (size_t i = 0; i < skin.joints.size(); ++i) {
    Mat4 b = Mat4::Identity();
    if (!ibm.empty())
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) b(r, c) = ibm[i * 16 + c * 4 + r];
    out->matrix.push_back(tree.world[skin.joints[i]] * b);
    out->joint.push_back(joint_of_node[skin.joints[i]]);
  }
  return Status::Ok();
}

// The vertex attributes of one primitive, as read (glTF space).
struct PrimitiveAttributes {
  size_t count = 0;  // vertices
  std::vector<double> pos, nor, col, uv, j0, w0, j1, w1;
  int color_components = 0;
};

int AttributeAccessor(const tinygltf::Primitive& prim, const std::string& name) {
  const auto it = prim.attributes.find(name);
  return it == prim.attributes.end() ? -1 : it->second;
}

// Reads the accessor of attribute `name` as one VEC<components> per vertex.
Status ReadPerVertex(const GltfAccessorReader& reader, int accessor, const std::string& where,
                     const std::string& name, int components, size_t count,
                     std::vector<double>* out) {
  int nc = 0;
  SFSAT_RETURN_IF_ERROR(reader.Read(accessor, where + ": " + name, out, &nc));
  if (nc != components || out->size() != count * components)
    return reader.Error(where,
                        name + ": expected one VEC" + std::to_string(components) + " per vertex");
  return Status::Ok();
}

// POSITION, NORMAL, COLOR_0 and, for a skinned node n, JOINTS_0/WEIGHTS_0
// (and the _1 set when both are there).
Status ReadVertexAttributes(const GltfAccessorReader& reader, const tinygltf::Primitive& prim,
                            const std::string& where, int n, bool skinned, PrimitiveAttributes* a) {
  const auto attr = [&](const char* name) { return AttributeAccessor(prim, name); };
  if (attr("POSITION") < 0) return reader.Error(where, "no POSITION attribute");
  int nc = 0;
  SFSAT_RETURN_IF_ERROR(reader.Read(attr("POSITION"), where + ": POSITION", &a->pos, &nc));
  if (nc != 3) return reader.Error(where, "POSITION: expected VEC3");
  const size_t count = a->pos.size() / 3;
  a->count = count;
  if (attr("NORMAL") >= 0) {
    SFSAT_RETURN_IF_ERROR(
        ReadPerVertex(reader, attr("NORMAL"), where, "NORMAL", 3, count, &a->nor));
  }
  if (attr("COLOR_0") >= 0) {
    SFSAT_RETURN_IF_ERROR(
        reader.Read(attr("COLOR_0"), where + ": COLOR_0", &a->col, &a->color_components));
    if ((a->color_components != 3 && a->color_components != 4) ||
        a->col.size() != count * a->color_components)
      return reader.Error(where, "COLOR_0: expected one VEC3 or VEC4 per vertex");
  }
  if (!skinned) return Status::Ok();
  if (attr("JOINTS_0") < 0)
    return reader.Error(where, "no JOINTS_0 attribute (node " + std::to_string(n) + " has a skin)");
  if (attr("WEIGHTS_0") < 0)
    return reader.Error(where,
                        "no WEIGHTS_0 attribute (node " + std::to_string(n) + " has a skin)");
  SFSAT_RETURN_IF_ERROR(
      ReadPerVertex(reader, attr("JOINTS_0"), where, "JOINTS_0", 4, count, &a->j0));
  SFSAT_RETURN_IF_ERROR(
      ReadPerVertex(reader, attr("WEIGHTS_0"), where, "WEIGHTS_0", 4, count, &a->w0));
  if (attr("JOINTS_1") >= 0 && attr("WEIGHTS_1") >= 0) {
    SFSAT_RETURN_IF_ERROR(
        ReadPerVertex(reader, attr("JOINTS_1"), where, "JOINTS_1", 4, count, &a->j1));
    SFSAT_RETURN_IF_ERROR(
        ReadPerVertex(reader, attr("WEIGHTS_1"), where, "WEIGHTS_1", 4, count, &a->w1));
  }
  // A vertex without a positive weight is bound rigidly (BlendInfluences); a
  // skinned primitive none of whose vertices has one would not follow the
  // skeleton at all, which is a broken file rather than a rigid part.
  const auto weighted = [&](size_t v) {
    for (const std::vector<double>* ws : {&a->w0, &a->w1})
      for (size_t i = 0; i < 4 && !ws->empty(); ++i)
        if ((*ws)[v * 4 + i] > 0) return true;
    return false;
  };
  bool any_weighted = false;
  for (size_t v = 0; v < count && !any_weighted; ++v) any_weighted = weighted(v);
  if (count > 0 && !any_weighted) {
    return reader.Error(where, "WEIGHTS_0 (accessor " + std::to_string(attr("WEIGHTS_0")) +
                                   "): the skin weights of all " + std::to_string(count) +
                                   " vertices are 0 (node " + std::to_string(n) +
                                   " has a skin the mesh would not follow)");
  }
  return Status::Ok();
}

// A primitive's base color: the material's factor, and its texture's image
// (-1: none) read through TEXCOORD_<texcoord> into a->uv.
struct PrimitiveMaterial {
  Eigen::Vector4d factor = Eigen::Vector4d(1, 1, 1, 1);
  int image = -1, texcoord = 0;
};

Status ReadMaterial(const GltfAccessorReader& reader, const tinygltf::Primitive& prim,
                    const std::string& where, const GltfWarn& warn, PrimitiveMaterial* material,
                    PrimitiveAttributes* a) {
  const tinygltf::Model& model = reader.model();
  if (prim.material >= 0) {
    if (prim.material >= static_cast<int>(model.materials.size()))
      return reader.Error(where, "material " + std::to_string(prim.material) + " does not exist");
    const auto& pbr = model.materials[prim.material].pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4)
      material->factor = Eigen::Vector4d(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                         pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
    const int tex = pbr.baseColorTexture.index;
    if (tex >= 0) {
      if (tex >= static_cast<int>(model.textures.size()))
        return reader.Error(where, "texture " + std::to_string(tex) + " does not exist");
      const int src = model.textures[tex].source;
      if (src >= 0 && src < static_cast<int>(model.images.size()) && model.images[src].width > 0 &&
          !model.images[src].image.empty()) {
        material->image = src;
        material->texcoord = pbr.baseColorTexture.texCoord;
      } else {
        warn(where + ": base color texture " + std::to_string(tex) +
             " has no decodable image; ignored");
      }
    }
  }
  if (material->image < 0) return Status::Ok();
  const std::string uv_name = "TEXCOORD_" + std::to_string(material->texcoord);
  const int uv_accessor = AttributeAccessor(prim, uv_name);
  if (uv_accessor < 0) {
    warn(where + ": textured but no " + uv_name + "; texture ignored");
    material->image = -1;
    return Status::Ok();
  }
  return ReadPerVertex(reader, uv_accessor, where, uv_name, 2, a->count, &a->uv);
}

// Vertex v of a skinned primitive: its blend matrix (sum of w_i * skin
// matrix_i over its JOINTS_0/_1 influences with positive weights,
// renormalised) and the 4 largest influences as skeleton joints and weights.
// Without weights the vertex is rigid on `rigid_joint` (blend = node_world).
Status BlendInfluences(const GltfAccessorReader& reader, const std::string& where,
                       const PrimitiveAttributes& a, size_t v, const NodeSkin& skin,
                       int rigid_joint, const Mat4& node_world, Mat4* blend,
                       std::array<uint16_t, kMaxInfluences>* vj,
                       std::array<float, kMaxInfluences>* vw) {
  std::vector<std::pair<double, int>> influences;  // weight, local joint
  for (int set = 0; set < 2; ++set) {
    const std::vector<double>& js = set == 0 ? a.j0 : a.j1;
    const std::vector<double>& ws = set == 0 ? a.w0 : a.w1;
    if (js.empty()) continue;
    for (int i = 0; i < 4; ++i) {
      const double wgt = ws[v * 4 + i];
      if (!(wgt > 0)) continue;
      const double local_value = js[v * 4 + i];
      if (!(local_value >= 0 && local_value < static_cast<double>(skin.matrix.size())))
        return reader.Error(where, "JOINTS_" + std::to_string(set) + " value " + Num(local_value) +
                                       " at vertex " + std::to_string(v) +
                                       " out of range (skin has " +
                                       std::to_string(skin.matrix.size()) + " joints)");
      const int local = static_cast<int>(local_value);
      influences.emplace_back(wgt, local);
    }
  }
  double sum = 0;
  for (const auto& e : influences) sum += e.first;
  *blend = Mat4::Zero();
  if (sum <= 0) {
    *blend = node_world;  // no weights: treat as rigid on the nearest joint
    (*vj)[0] = static_cast<uint16_t>(rigid_joint);
    (*vw)[0] = 1.0f;
    return Status::Ok();
  }
  for (const auto& e : influences) *blend += (e.first / sum) * skin.matrix[e.second];
  // Keep the file's order unless there are more than 4 influences.
  if (influences.size() > static_cast<size_t>(kMaxInfluences))
    std::stable_sort(influences.begin(), influences.end(),
                     [](const auto& x, const auto& y) { return x.first > y.first; });
  const size_t keep = std::min<size_t>(influences.size(), kMaxInfluences);
  double keep_sum = 0;
  for (size_t i = 0; i < keep; ++i) keep_sum += influences[i].first;
  float fsum = 0;
  for (size_t i = 0; i < keep; ++i) {
    (*vj)[i] = static_cast<uint16_t>(skin.joint[influences[i].second]);
    (*vw)[i] = static_cast<float>(influences[i].first / keep_sum);
    fsum += (*vw)[i];
  }
  (*vw)[0] += 1.0f - fsum;
  return Status::Ok();
}

// How one mesh node's vertices are placed.
struct NodeBinding {
  int node = -1;
  bool skinned = false;
  NodeSkin skin;         // skinned nodes
  int rigid_joint = 0;   // nearest ancestor-or-self joint
  Mat4 world;            // the node's rest world transform
  Mat3 sfsat_from_gltf;  // axes times unit scale
};

// Appends the primitive's vertices (rest-pose world positions in sfsat axes,
// normals, sRGB colors, influences) to `mesh`.
Status AppendVertices(const GltfAccessorReader& reader, const std::string& where,
                      const PrimitiveAttributes& a, const PrimitiveMaterial& material,
                      const NodeBinding& binding, AvatarMesh* mesh) {
  const Mat4& node_world = binding.world;
  const Mat3 node_normal = node_world.block<3, 3>(0, 0).inverse().transpose();
  for (size_t v = 0; v < a.count; ++v) {
    const Eigen::Vector4d p(a.pos[v * 3], a.pos[v * 3 + 1], a.pos[v * 3 + 2], 1.0);
    Eigen::Vector4d pw;
    Vec3 nw = Vec3::Zero();
    const bool has_normal = !a.nor.empty();
    const Vec3 nl =
        has_normal ? Vec3(a.nor[v * 3], a.nor[v * 3 + 1], a.nor[v * 3 + 2]) : Vec3::Zero();
    std::array<uint16_t, kMaxInfluences> vj{};
    std::array<float, kMaxInfluences> vw{};
    if (binding.skinned) {
      Mat4 blend;
      SFSAT_RETURN_IF_ERROR(BlendInfluences(reader, where, a, v, binding.skin, binding.rigid_joint,
                                            node_world, &blend, &vj, &vw));
      pw = blend * p;
      if (has_normal) nw = blend.block<3, 3>(0, 0).inverse().transpose() * nl;
    } else {
      pw = node_world * p;
      if (has_normal) nw = node_normal * nl;
      vj[0] = static_cast<uint16_t>(binding.rigid_joint);
      vw[0] = 1.0f;
    }
    mesh->positions.push_back((binding.sfsat_from_gltf * pw.head<3>()).cast<float>());
    mesh->normals.push_back(has_normal && nw.norm() > 1e-12
                                ? Eigen::Vector3f((SfsatFromGltf() * nw.normalized()).cast<float>())
                                : Eigen::Vector3f::Zero());
    Eigen::Vector3d c = material.factor.head<3>();
    if (!a.col.empty())
      for (int k = 0; k < 3; ++k) c[k] *= a.col[v * a.color_components + k];
    mesh->colors.push_back(
        Eigen::Vector3f(LinearToSrgb(c.x()), LinearToSrgb(c.y()), LinearToSrgb(c.z())));
    mesh->joints.push_back(vj);
    mesh->weights.push_back(vw);
  }
  return Status::Ok();
}

// Appends the primitive's triangles over its vertices from `base` (turned
// round under a mirroring node transform), and area-weighted normals when the
// file gives none.
Status AppendTriangles(const GltfAccessorReader& reader, const tinygltf::Primitive& prim,
                       const std::string& where, const PrimitiveAttributes& a, size_t base,
                       bool mirrored, AvatarMesh* mesh) {
  std::vector<std::array<uint32_t, 3>> tris;
  SFSAT_RETURN_IF_ERROR(PrimitiveTriangles(reader, prim, a.count, where, &tris));
  for (auto t : tris) {
    if (mirrored) std::swap(t[1], t[2]);
    mesh->triangles.push_back({static_cast<uint32_t>(t[0] + base),
                               static_cast<uint32_t>(t[1] + base),
                               static_cast<uint32_t>(t[2] + base)});
  }
  if (!a.nor.empty()) return Status::Ok();
  for (const auto& t : tris) {
    const Eigen::Vector3f pa = mesh->positions[base + t[0]], pb = mesh->positions[base + t[1]],
                          pc = mesh->positions[base + t[2]];
    Eigen::Vector3f fn = (pb - pa).cross(pc - pa);
    if (mirrored) fn = -fn;
    for (uint32_t k : t) mesh->normals[base + k] += fn;
  }
  for (size_t v = base; v < mesh->positions.size(); ++v)
    if (mesh->normals[v].norm() > 0) mesh->normals[v].normalize();
  return Status::Ok();
}

// The base color texture of a primitive's vertex range (image -1: none).
struct PrimitiveTexture {
  int image = -1;
  size_t first_vertex = 0, end_vertex = 0;
  std::vector<Eigen::Vector2f> uvs;
};

// The textures of all primitives read so far.
struct MeshTextures {
  std::vector<PrimitiveTexture> primitives;
  bool all_textured = true;
};

// Reads one primitive of mesh node `binding.node` into `mesh`. Points and
// lines primitives are skipped with a warning.
Status ReadPrimitive(const GltfAccessorReader& reader, const tinygltf::Primitive& prim,
                     const std::string& where, const NodeBinding& binding, const GltfWarn& warn,
                     AvatarMesh* mesh, MeshTextures* textures, bool* any_mesh) {
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    warn(where + ": mode " + std::to_string(mode) + " (points/lines) skipped");
    return Status::Ok();
  }
  PrimitiveAttributes a;
  SFSAT_RETURN_IF_ERROR(
      ReadVertexAttributes(reader, prim, where, binding.node, binding.skinned, &a));
  PrimitiveMaterial material;
  SFSAT_RETURN_IF_ERROR(ReadMaterial(reader, prim, where, warn, &material, &a));

  const size_t base = mesh->positions.size();
  const bool mirrored = !binding.skinned && binding.world.block<3, 3>(0, 0).determinant() < 0;
  SFSAT_RETURN_IF_ERROR(AppendVertices(reader, where, a, material, binding, mesh));
  SFSAT_RETURN_IF_ERROR(AppendTriangles(reader, prim, where, a, base, mirrored, mesh));
  PrimitiveTexture pt;
  pt.image = material.image;
  pt.first_vertex = base;
  pt.end_vertex = mesh->positions.size();
  if (material.image >= 0)
    for (size_t v = 0; v < a.count; ++v)
      pt.uvs.emplace_back(static_cast<float>(a.uv[v * 2]), static_cast<float>(a.uv[v * 2 + 1]));
  else
    textures->all_textured = false;
  textures->primitives.push_back(std::move(pt));
  *any_mesh = true;
  return Status::Ok();
}

// Keeps one image shared by every primitive as the avatar texture, otherwise
// samples the textures into the vertex colors.
void ResolveTextures(const tinygltf::Model& model, const MeshTextures& textures,
                     const GltfWarn& warn, AvatarMesh* mesh) {
  std::set<int> images;
  for (const auto& t : textures.primitives)
    if (t.image >= 0) images.insert(t.image);
  if (images.empty()) return;
  if (textures.all_textured && images.size() == 1) {
    const tinygltf::Image& img = model.images[*images.begin()];
    mesh->texture =
        cv::Mat(img.height, img.width, CV_8UC3, const_cast<unsigned char*>(img.image.data()))
            .clone();
    mesh->uvs.resize(mesh->positions.size());
    for (const auto& t : textures.primitives)
      for (size_t v = t.first_vertex; v < t.end_vertex; ++v)
        mesh->uvs[v] = t.uvs[v - t.first_vertex];
    return;
  }
  warn(
      "several base color textures (or textured and untextured primitives): textures "
      "sampled into vertex colors");
  for (const auto& t : textures.primitives) {
    if (t.image < 0) continue;
    SampledTexture sampler{&model.images[t.image]};
    for (size_t v = t.first_vertex; v < t.end_vertex; ++v) {
      const Eigen::Vector2f& uv = t.uvs[v - t.first_vertex];
      const Eigen::Vector3d texel = sampler.Sample(uv.x(), uv.y());
      mesh->colors[v] = (mesh->colors[v].cast<double>().cwiseProduct(texel)).cast<float>();
    }
  }
}

}  // namespace

Status ReadGltfMesh(const GltfAccessorReader& reader, const GltfNodeTree& tree,
                    const std::vector<int>& joint_of_node,
                    const Eigen::Matrix3d& sfsat_from_gltf_scaled, const GltfWarn& warn,
                    AvatarMesh* mesh) {
  const tinygltf::Model& model = reader.model();
  MeshTextures textures;
  bool any_mesh = false;
  for (int n : tree.scene_nodes) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.mesh < 0) continue;
    if (node.mesh >= static_cast<int>(model.meshes.size()))
      return reader.Error("node " + std::to_string(n),
                          "mesh " + std::to_string(node.mesh) + " does not exist");
    const tinygltf::Mesh& gm = model.meshes[node.mesh];
    NodeBinding binding;
    binding.node = n;
    binding.skinned = node.skin >= 0;
    binding.world = tree.world[n];
    binding.sfsat_from_gltf = sfsat_from_gltf_scaled;
    if (binding.skinned) {
      SFSAT_RETURN_IF_ERROR(ReadNodeSkin(reader, tree, joint_of_node, node.skin, &binding.skin));
    }
    for (int a = n; a >= 0; a = tree.parent[a])
      if (joint_of_node[a] >= 0) {
        binding.rigid_joint = joint_of_node[a];
        break;
      }
    if (!gm.weights.empty() || std::any_of(gm.primitives.begin(), gm.primitives.end(),
                                           [](const auto& p) { return !p.targets.empty(); }))
      warn("mesh " + std::to_string(node.mesh) + ": morph targets ignored");
    for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const std::string where =
          "mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(pi);
      SFSAT_RETURN_IF_ERROR(ReadPrimitive(reader, gm.primitives[pi], where, binding, warn, mesh,
                                          &textures, &any_mesh));
    }
  }
  if (!any_mesh || mesh->positions.empty())
    return Status::Error(reader.file() + ": no triangle mesh in the scene");
  ResolveTextures(model, textures, warn, mesh);
  return Status::Ok();
}

}  // namespace sfsat
