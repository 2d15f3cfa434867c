// LoadGltfAvatar (gltf_io.h): the file through tinygltf, its node tree, the
// skeleton (the used skins' joints joined into one tree), the mesh
// (gltf_mesh_reader.h), roles, and the placement of the result.
#include <tiny_gltf.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "core/geometry/rotation.h"
#include "core/io/contained_path.h"
#include "core/io/json_fields.h"
#include "core/io/text_file.h"
#include "renderer/avatar/gltf_accessors.h"
#include "renderer/avatar/gltf_conventions.h"
#include "renderer/avatar/gltf_io.h"
#include "renderer/avatar/gltf_mesh_reader.h"

namespace sfsat {
namespace {

using Mat4 = Eigen::Matrix4d;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

std::string Str(int64_t v) { return std::to_string(v); }

// Decodes embedded or external images with OpenCV; pixels are stored as 8-bit
// BGR (this loader's own convention, read by gltf_mesh_reader.cc).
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

// The JSON of a .gltf file (the whole text) or of a .glb (its first chunk); empty
// when a .glb's header is unreadable (tinygltf then names the problem).
std::string GltfJsonText(const std::string& path, bool binary) {
  std::ifstream in(path, std::ios::binary);
  std::string json_text;
  if (binary) {
    unsigned char header[20] = {};
    in.read(reinterpret_cast<char*>(header), sizeof(header));
    if (in.gcount() != sizeof(header)) return json_text;
    uint32_t chunk_length = 0;
    std::memcpy(&chunk_length, header + 12, 4);
    std::error_code ec;
    const uintmax_t file_size = std::filesystem::file_size(path, ec);
    if (ec || chunk_length > file_size - sizeof(header)) return json_text;
    json_text.resize(chunk_length);
    in.read(json_text.data(), chunk_length);
  } else {
    std::stringstream buffer;
    buffer << in.rdbuf();
    json_text = buffer.str();
  }
  return json_text;
}

// The URI with its %XX escapes decoded, as a file name ("a%2Fb" is "a/b").
std::string PercentDecoded(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uri[i + 1]) &&
        std::isxdigit(uri[i + 2])) {
      out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

// Every external buffer and image URI names a file inside the glTF file's
// folder: relative, without "..", so a hostile file cannot make the loader read
// elsewhere (data: URIs are embedded and need no file).
Status CheckGltfUris(const std::string& path, const std::string& json_text) {
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return Status::Ok();  // tinygltf names the problem
  for (const char* list : {"buffers", "images"}) {
    if (!j.contains(list) || !j[list].is_array()) continue;
    for (size_t i = 0; i < j[list].size(); ++i) {
      const nlohmann::json& entry = j[list][i];
      if (!entry.is_object() || !entry.contains("uri") || !entry["uri"].is_string()) continue;
      const std::string uri = entry["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      SFSAT_RETURN_IF_ERROR(CheckRelativePathInside(
          PercentDecoded(uri), path + ": field '" + list + "[" + Str(i) + "].uri'"));
    }
  }
  return Status::Ok();
}

// The file is glTF 2.0: a .glb header's version is 2 and the JSON's
// asset.version starts with "2." (glTF 1.0 files differ in layout and are refused
// rather than misread).
Status CheckGltfVersion(const std::string& path, bool binary, const std::string& json_text) {
  if (binary) {
    std::ifstream in(path, std::ios::binary);
    unsigned char header[8] = {};
    in.read(reinterpret_cast<char*>(header), sizeof(header));
    if (in.gcount() == sizeof(header)) {
      uint32_t version = 0;
      std::memcpy(&version, header + 4, 4);
      if (version != 2) {
        return Status::Error(path + ": GLB header version " + Str(version) +
                             " is not supported (expected 2: glTF 2.0)");
      }
    }
  }
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("asset") || !j["asset"].is_object()) return Status::Ok();
  const nlohmann::json& version = j["asset"]["version"];
  if (version.is_string() && version.get<std::string>().rfind("2.", 0) != 0) {
    return Status::Error(path + ": field 'asset.version': glTF " + version.get<std::string>() +
                         " is not supported (expected 2.x)");
  }
  return Status::Ok();
}

// Parses a .glb (by its magic) or .gltf file into `model`.
Status ParseGltfFile(const std::string& path, const GltfWarn& warn, tinygltf::Model* model) {
  const std::string& file = path;
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  if (!IsRegularFile(path)) return Status::Error(file + ": no such file");
  bool binary = false;
  {
    std::ifstream in(path, std::ios::binary);
    char magic[4] = {0, 0, 0, 0};
    in.read(magic, 4);
    binary = in.gcount() == 4 && std::memcmp(magic, "glTF", 4) == 0;
  }
  const std::string json_text = GltfJsonText(path, binary);
  SFSAT_RETURN_IF_ERROR(CheckJsonNestingDepth(json_text, path, kMaxGltfJsonDepth));
  SFSAT_RETURN_IF_ERROR(CheckGltfVersion(path, binary, json_text));
  SFSAT_RETURN_IF_ERROR(CheckGltfUris(path, json_text));
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&DecodeImageWithOpenCv, nullptr);
  std::string err, warn_text;
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromFile(model, &err, &warn_text, path)
                : loader.LoadASCIIFromFile(model, &err, &warn_text, path);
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
  return Status::Ok();
}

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

// Node n and its ancestors up to (not including) the first one already done,
// nearest first; a cycle or a path longer than kMaxGltfNodeDepth is an error.
Status PendingAncestors(const GltfAccessorReader& reader, const std::vector<int>& parent,
                        const std::vector<int>& depth, int n, std::vector<int>* chain) {
  chain->clear();
  for (int m = n; m >= 0 && depth[m] == 0; m = parent[m]) {
    chain->push_back(m);
    if (static_cast<int>(chain->size()) > kMaxGltfNodeDepth + 1) {
      // A cycle (which never reaches a root) or a chain too deep.
      std::vector<bool> seen(parent.size(), false);
      for (int a = n; a >= 0; a = parent[a]) {
        if (seen[a]) return reader.Error("node " + Str(a), "is its own ancestor (cycle)");
        seen[a] = true;
      }
      return reader.Error("node " + Str(n),
                          "lies deeper than " + Str(kMaxGltfNodeDepth) + " nodes below its root");
    }
  }
  return Status::Ok();
}

// Parents (each node has at most one) and rest world transforms of all nodes;
// a cycle, or a path from a root deeper than kMaxGltfNodeDepth nodes, is an error.
// Iterative, so that a long chain of nodes cannot exhaust the stack.
Status ReadNodeHierarchy(const GltfAccessorReader& reader, GltfNodeTree* tree) {
  const tinygltf::Model& model = reader.model();
  const int num_nodes = static_cast<int>(model.nodes.size());
  std::vector<int>& parent = tree->parent;
  parent.assign(num_nodes, -1);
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
  std::vector<Mat4>& world = tree->world;
  world.resize(num_nodes);               // each set below
  std::vector<int> depth(num_nodes, 0);  // 1 for a root; 0 not done yet
  std::vector<int> chain;
  for (int n = 0; n < num_nodes; ++n) {
    SFSAT_RETURN_IF_ERROR(PendingAncestors(reader, parent, depth, n, &chain));
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int m = *it;
      const int p = parent[m];
      depth[m] = p >= 0 ? depth[p] + 1 : 1;
      if (depth[m] > kMaxGltfNodeDepth) {
        return reader.Error("node " + Str(m),
                            "lies deeper than " + Str(kMaxGltfNodeDepth) + " nodes below its root");
      }
      world[m] = (p >= 0 ? world[p] : Mat4::Identity()) * NodeLocalMatrix(model.nodes[m]);
    }
  }
  return Status::Ok();
}

// The default scene's nodes (else those of every root), depth first, parents
// first.
Status CollectSceneNodes(const GltfAccessorReader& reader, GltfNodeTree* tree) {
  const tinygltf::Model& model = reader.model();
  const int num_nodes = static_cast<int>(model.nodes.size());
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
      if (tree->parent[n] < 0) scene_roots.push_back(n);
  }
  std::vector<int> stack(scene_roots.rbegin(), scene_roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    tree->scene_nodes.push_back(n);
    const auto& ch = model.nodes[n].children;
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  return Status::Ok();
}

// The nodes that become skeleton joints, in parents-first order.
struct SkeletonNodes {
  std::vector<int> order;          // joint nodes, parents first
  std::vector<int> joint_of_node;  // per node: its joint, -1 if none
  bool synthetic_root = false;     // joint 0 is an added 'skeleton_root'
  int num_joints = 0;
};

// Marks the joints of the skins that the scene's mesh nodes use.
Status MarkSkinJoints(const GltfAccessorReader& reader, const GltfNodeTree& tree,
                      std::vector<bool>* in_skeleton) {
  const tinygltf::Model& model = reader.model();
  const int num_nodes = static_cast<int>(model.nodes.size());
  std::set<int> used_skins;
  for (int n : tree.scene_nodes) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.mesh >= 0 && node.skin >= 0) {
      if (node.skin >= static_cast<int>(model.skins.size()))
        return reader.Error("node " + Str(n), "skin " + Str(node.skin) + " does not exist");
      used_skins.insert(node.skin);
    }
  }
  if (used_skins.empty())
    return Status::Error(reader.file() +
                         ": no skinned mesh: no node of the scene has both 'mesh' and 'skin'");
  in_skeleton->assign(num_nodes, false);
  for (int s : used_skins) {
    if (model.skins[s].joints.empty()) return reader.Error("skin " + Str(s), "has no joints");
    for (int j : model.skins[s].joints) {
      if (j < 0 || j >= num_nodes)
        return reader.Error("skin " + Str(s), "joint node " + Str(j) + " does not exist");
      (*in_skeleton)[j] = true;
    }
  }
  return Status::Ok();
}

// Adds the nodes that connect the marked joints into one tree: those between a
// joint and its nearest joint ancestor, and, when several trees remain, the
// paths to their lowest common ancestor. Returns false when they have none
// (the caller adds a synthetic root).
bool ConnectSkeleton(const std::vector<int>& parent, std::vector<bool>* in_skeleton) {
  const int num_nodes = static_cast<int>(parent.size());
  std::vector<bool>& marked = *in_skeleton;
  for (int n = 0; n < num_nodes; ++n) {
    if (!marked[n]) continue;
    std::vector<int> path;
    int a = parent[n];
    while (a >= 0 && !marked[a]) {
      path.push_back(a);
      a = parent[a];
    }
    if (a >= 0)
      for (int p : path) marked[p] = true;
  }
  std::vector<int> tops;  // joints without a joint ancestor
  for (int n = 0; n < num_nodes; ++n) {
    if (!marked[n]) continue;
    int a = parent[n];
    while (a >= 0 && !marked[a]) a = parent[a];
    if (a < 0) tops.push_back(n);
  }
  if (tops.size() <= 1) return true;
  // Join the trees at their lowest common ancestor.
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
  if (lca < 0) return false;
  for (int t : tops)
    for (int a = t; a != lca; a = parent[a]) marked[a] = true;
  marked[lca] = true;
  return true;
}

StatusOr<SkeletonNodes> SelectSkeletonNodes(const GltfAccessorReader& reader,
                                            const GltfNodeTree& tree, const GltfWarn& warn) {
  const tinygltf::Model& model = reader.model();
  const int num_nodes = static_cast<int>(model.nodes.size());
  std::vector<bool> in_skeleton;
  SFSAT_RETURN_IF_ERROR(MarkSkinJoints(reader, tree, &in_skeleton));
  SkeletonNodes nodes;
  if (!ConnectSkeleton(tree.parent, &in_skeleton)) {
    nodes.synthetic_root = true;
    warn("skin joints form several trees; added a joint 'skeleton_root' at the origin");
  }
  // Parents-first order: depth-first over all nodes from the roots.
  std::vector<int> stack;
  for (int n = num_nodes - 1; n >= 0; --n)
    if (tree.parent[n] < 0) stack.push_back(n);
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (in_skeleton[n]) nodes.order.push_back(n);
    const auto& ch = model.nodes[n].children;
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  const int offset = nodes.synthetic_root ? 1 : 0;
  nodes.joint_of_node.assign(num_nodes, -1);
  for (size_t i = 0; i < nodes.order.size(); ++i)
    nodes.joint_of_node[nodes.order[i]] = static_cast<int>(i) + offset;
  nodes.num_joints = static_cast<int>(nodes.order.size()) + offset;
  return nodes;
}

// Joint names and parents, and the joint frames in sfsat axes (before
// placement) with scale removed.
void BuildJoints(const tinygltf::Model& model, const GltfNodeTree& tree, const SkeletonNodes& nodes,
                 const Mat3& axes, const GltfWarn& warn, std::vector<Joint>* joints,
                 std::vector<Rigid3d>* world_from_joint) {
  const int offset = nodes.synthetic_root ? 1 : 0;
  world_from_joint->assign(nodes.num_joints, Rigid3d());
  joints->assign(nodes.num_joints, Joint());
  std::set<std::string> names;
  if (nodes.synthetic_root) {
    (*joints)[0].name = "skeleton_root";
    names.insert((*joints)[0].name);
  }
  for (size_t i = 0; i < nodes.order.size(); ++i) {
    const int n = nodes.order[i];
    const int j = static_cast<int>(i) + offset;
    const Mat4& w = tree.world[n];
    const Mat3 r = PolarRotation(SfsatFromGltf() * w.block<3, 3>(0, 0));
    (*world_from_joint)[j] =
        Rigid3d(Eigen::Quaterniond(r).normalized(), axes * w.block<3, 1>(0, 3));
    std::string name = model.nodes[n].name.empty() ? "node_" + Str(n) : model.nodes[n].name;
    if (names.count(name)) {
      warn("joint name '" + name + "' is used twice; node " + Str(n) + " renamed");
      name += "_node" + Str(n);
    }
    names.insert(name);
    (*joints)[j].name = name;
    int a = tree.parent[n];
    while (a >= 0 && nodes.joint_of_node[a] < 0) a = tree.parent[a];
    (*joints)[j].parent = a >= 0 ? nodes.joint_of_node[a] : (nodes.synthetic_root ? 0 : -1);
  }
}

// Roles from the role map, else joints named like a canonical role get it.
Status AssignRoles(const std::string& file, const RoleMap* roles, std::vector<Joint>* joints) {
  Skeleton skeleton_for_roles(*joints);
  if (roles) {
    const Status s = ApplyRoleMap(*roles, &skeleton_for_roles);
    if (!s.ok()) return Status::Error(file + ": " + s.message());
  } else {
    std::set<std::string> used;
    for (Joint& j : skeleton_for_roles.mutable_joints())
      if (IsCanonicalRole(j.name) && used.insert(j.name).second) j.role = j.name;
  }
  *joints = skeleton_for_roles.joints();
  return Status::Ok();
}

int FindRole(const std::vector<Joint>& joints, const std::string& role) {
  for (int j = 0; j < static_cast<int>(joints.size()); ++j)
    if (joints[j].role == role) return j;
  return -1;
}

// The quarter turn about +Z that points the subject's right side (from the
// shoulder and hip roles) to +X; identity without those roles.
Eigen::Matrix3f FacingTurn(const std::vector<Joint>& joints,
                           const std::vector<Rigid3d>& world_from_joint) {
  Eigen::Matrix3f rotate = Eigen::Matrix3f::Identity();
  Vec3 right_dir = Vec3::Zero();
  for (const char* part : {"shoulder", "hip"}) {
    const int l = FindRole(joints, std::string("left_") + part),
              r = FindRole(joints, std::string("right_") + part);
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
  return rotate;
}

// Placement (GltfLoadOptions): facing, scale, ground, centre; mesh and joint
// frames move together.
Status PlaceAvatar(const GltfLoadOptions& options, const std::string& file,
                   const std::vector<Joint>& joints, std::vector<Rigid3d>* world_from_joint,
                   AvatarMesh* mesh) {
  if (options.face_plus_y) {
    const Eigen::Matrix3f rotate = FacingTurn(joints, *world_from_joint);
    if (!rotate.isIdentity()) {
      for (auto& p : mesh->positions) p = rotate * p;
      for (auto& nn : mesh->normals) nn = rotate * nn;
      const Eigen::Quaterniond q(rotate.cast<double>());
      for (auto& w : *world_from_joint) w = Rigid3d(q, Vec3::Zero()) * w;
    }
  }
  float z_min = std::numeric_limits<float>::infinity(), z_max = -z_min;
  for (const auto& p : mesh->positions) {
    z_min = std::min(z_min, p.z());
    z_max = std::max(z_max, p.z());
  }
  if (options.target_height_m > 0) {
    if (!(z_max > z_min)) return Status::Error(file + ": mesh has no vertical extent to rescale");
    const double scale = options.target_height_m / (static_cast<double>(z_max) - z_min);
    for (auto& p : mesh->positions) p = (p.cast<double>() * scale).cast<float>();
    for (auto& w : *world_from_joint) w.translation *= scale;
    z_min = static_cast<float>(z_min * scale);
  }
  Vec3 shift = Vec3::Zero();
  if (options.place_on_ground) shift.z() = -z_min;
  if (options.centre_xy) {
    int centre = FindRole(joints, "pelvis");
    if (centre < 0) centre = 0;
    shift.x() = -(*world_from_joint)[centre].translation.x();
    shift.y() = -(*world_from_joint)[centre].translation.y();
  }
  if (!shift.isZero()) {
    for (auto& p : mesh->positions) p = (p.cast<double>() + shift).cast<float>();
    for (auto& w : *world_from_joint) w.translation += shift;
  }
  return Status::Ok();
}

}  // namespace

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
  const GltfWarn warn = [&](const std::string& w) {
    if (warnings) warnings->push_back(file + ": " + w);
  };
  tinygltf::Model model;
  SFSAT_RETURN_IF_ERROR(ParseGltfFile(path, warn, &model));
  const GltfAccessorReader reader(model, file);
  if (model.skins.empty())
    return Status::Error(
        file + ": no skin: the avatar loader needs a skinned mesh (glTF 'skins' is empty)");

  GltfNodeTree tree;
  SFSAT_RETURN_IF_ERROR(ReadNodeHierarchy(reader, &tree));
  SFSAT_RETURN_IF_ERROR(CollectSceneNodes(reader, &tree));
  SFSAT_ASSIGN_OR_RETURN(const SkeletonNodes nodes, SelectSkeletonNodes(reader, tree, warn));
  const Mat3 axes = SfsatFromGltf() * options.unit_scale_m;
  std::vector<Joint> joints;
  std::vector<Rigid3d> world_from_joint;
  BuildJoints(model, tree, nodes, axes, warn, &joints, &world_from_joint);

  Avatar avatar;
  avatar.name = std::filesystem::path(path).stem().string();
  SFSAT_RETURN_IF_ERROR(ReadGltfMesh(reader, tree, nodes.joint_of_node, axes, warn, &avatar.mesh));
  SFSAT_RETURN_IF_ERROR(AssignRoles(file, roles, &joints));
  SFSAT_RETURN_IF_ERROR(PlaceAvatar(options, file, joints, &world_from_joint, &avatar.mesh));
  for (int j = 0; j < nodes.num_joints; ++j) {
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
