// glTF avatar I/O: round trip of the procedural avatar, the shared third-party
// files (RobotExpressive, RiggedSimple) and hostile inputs.
#include "renderer/avatar/gltf_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "core/geometry/rotation.h"
#include "renderer/avatar/procedural_avatar.h"

namespace sfsat {
namespace {

using ::testing::HasSubstr;

std::string TmpDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/gltf_io_test/" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

std::string SharedAvatar(const std::string& file) {
  return std::string(SFSAT_SHARED_DATA_DIR) + "/avatars/" + file;
}

const Avatar& DefaultAvatar() {
  static const Avatar* avatar = new Avatar(MakeProceduralAvatar(ProceduralAvatarParams()).value());
  return *avatar;
}

// Reference LBS in double precision (independent of renderer/avatar/skinning.h).
std::vector<Eigen::Vector3d> SkinnedPositions(const Avatar& a, const SkeletonPose& pose) {
  const std::vector<Rigid3d> rest = a.skeleton.WorldFromJointRest();
  const std::vector<Rigid3d> posed = a.skeleton.WorldFromJoint(pose);
  std::vector<Eigen::Matrix4d> skin(rest.size());
  for (size_t j = 0; j < rest.size(); ++j) skin[j] = (posed[j] * rest[j].Inverse()).ToMatrix();
  std::vector<Eigen::Vector3d> out;
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    for (int i = 0; i < kMaxInfluences; ++i) m += a.mesh.weights[v][i] * skin[a.mesh.joints[v][i]];
    out.push_back((m * a.mesh.positions[v].cast<double>().homogeneous()).head<3>());
  }
  return out;
}

SkeletonPose SomePose(const Skeleton& s) {
  SkeletonPose pose = SkeletonPose::Rest(s.num_joints());
  pose.root_translation = Eigen::Vector3d(0.1, -0.2, 0.05);
  for (int j = 0; j < s.num_joints(); ++j)
    pose.local_rotations[j] = QuaternionFromAngleAxis(Eigen::Vector3d(
        0.3 * std::sin(j + 1.0), 0.2 * std::cos(2.0 * j), 0.25 * std::sin(3.0 * j)));
  return pose;
}

Eigen::Vector3f MinCorner(const Avatar& a) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f);
  for (const auto& p : a.mesh.positions) lo = lo.cwiseMin(p);
  return lo;
}
Eigen::Vector3f MaxCorner(const Avatar& a) {
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(-1e30f);
  for (const auto& p : a.mesh.positions) hi = hi.cwiseMax(p);
  return hi;
}

TEST(GltfIoTest, WritesStandardSkinnedGlbYUp) {
  const std::string path = TmpDir("write") + "/default.glb";
  ASSERT_TRUE(WriteAvatarGlb(path, DefaultAvatar()).ok());
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
  EXPECT_EQ(model.asset.version, "2.0");
  ASSERT_EQ(model.meshes.size(), 1u);
  ASSERT_EQ(model.meshes[0].primitives.size(), 1u);
  const auto& attributes = model.meshes[0].primitives[0].attributes;
  for (const char* name : {"POSITION", "NORMAL", "COLOR_0", "JOINTS_0", "WEIGHTS_0"})
    EXPECT_EQ(attributes.count(name), 1u) << name;
  EXPECT_GE(model.meshes[0].primitives[0].indices, 0);
  ASSERT_EQ(model.skins.size(), 1u);
  EXPECT_EQ(model.skins[0].joints.size(), 21u);
  EXPECT_GE(model.skins[0].inverseBindMatrices, 0);
  // glTF is Y up: the 1.75 m height is along +Y, the POSITION bounds say so.
  const tinygltf::Accessor& pos = model.accessors[attributes.at("POSITION")];
  ASSERT_EQ(pos.maxValues.size(), 3u);
  EXPECT_NEAR(pos.maxValues[1] - pos.minValues[1], 1.75, 0.01);
  EXPECT_NEAR(pos.minValues[1], 0.0, 1e-6);
}

TEST(GltfIoTest, RoundTripIsIdentical) {
  const Avatar& a = DefaultAvatar();
  const std::string path = TmpDir("round_trip") + "/default.glb";
  ASSERT_TRUE(WriteAvatarGlb(path, a).ok());
  auto loaded = LoadGltfAvatar(path, nullptr);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  const Avatar& b = *loaded;
  // Skeleton: names, parents, roles, rest transforms.
  ASSERT_EQ(b.skeleton.num_joints(), a.skeleton.num_joints());
  for (int j = 0; j < a.skeleton.num_joints(); ++j) {
    const Joint& ja = a.skeleton.joint(j);
    const Joint& jb = b.skeleton.joint(j);
    EXPECT_EQ(jb.name, ja.name);
    EXPECT_EQ(jb.parent, ja.parent);
    EXPECT_EQ(jb.role, ja.role);
    EXPECT_LT(
        (jb.parent_from_joint_rest.translation - ja.parent_from_joint_rest.translation).norm(),
        1e-6)
        << ja.name;
    EXPECT_LT(
        jb.parent_from_joint_rest.rotation.angularDistance(ja.parent_from_joint_rest.rotation),
        1e-6)
        << ja.name;
  }
  // Mesh attributes.
  ASSERT_EQ(b.mesh.num_vertices(), a.mesh.num_vertices());
  EXPECT_EQ(b.mesh.triangles, a.mesh.triangles);
  EXPECT_EQ(b.mesh.joints, a.mesh.joints);
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    ASSERT_LT((b.mesh.positions[v] - a.mesh.positions[v]).norm(), 1e-5f) << v;
    ASSERT_LT((b.mesh.normals[v] - a.mesh.normals[v]).norm(), 1e-5f) << v;
    ASSERT_LT((b.mesh.colors[v] - a.mesh.colors[v]).norm(), 1e-4f) << v;
    for (int i = 0; i < kMaxInfluences; ++i)
      ASSERT_NEAR(b.mesh.weights[v][i], a.mesh.weights[v][i], 1e-6f);
  }
  // Skinned vertices at the rest pose and at a non-trivial pose.
  for (const SkeletonPose& pose :
       {SkeletonPose::Rest(a.skeleton.num_joints()), SomePose(a.skeleton)}) {
    const auto pa = SkinnedPositions(a, pose);
    const auto pb = SkinnedPositions(b, pose);
    double max_error = 0;
    for (size_t v = 0; v < pa.size(); ++v) max_error = std::max(max_error, (pa[v] - pb[v]).norm());
    EXPECT_LT(max_error, 1e-5);
  }
}

TEST(GltfIoTest, RoundTripKeepsATexture) {
  Avatar a = DefaultAvatar();
  a.mesh.texture = cv::Mat(8, 16, CV_8UC3);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      a.mesh.texture.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 15, y * 30, 200);
  a.mesh.uvs.resize(a.mesh.positions.size());
  for (int v = 0; v < a.mesh.num_vertices(); ++v)
    a.mesh.uvs[v] =
        Eigen::Vector2f(a.mesh.positions[v].x() + 0.5f, 1.0f - a.mesh.positions[v].z() / 1.75f);
  const std::string path = TmpDir("texture") + "/textured.glb";
  ASSERT_TRUE(WriteAvatarGlb(path, a).ok());
  auto b = LoadGltfAvatar(path, nullptr);
  ASSERT_TRUE(b.ok()) << b.message();
  ASSERT_FALSE(b->mesh.texture.empty());
  ASSERT_EQ(b->mesh.texture.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(b->mesh.texture, a.mesh.texture, cv::NORM_INF), 0.0);
  ASSERT_EQ(b->mesh.uvs.size(), a.mesh.uvs.size());
  for (size_t v = 0; v < a.mesh.uvs.size(); v += 97)
    EXPECT_LT((b->mesh.uvs[v] - a.mesh.uvs[v]).norm(), 1e-6f);
}

TEST(GltfIoTest, LoadsRobotExpressive) {
  const std::string path = SharedAvatar("RobotExpressive.glb");
  ASSERT_TRUE(std::filesystem::exists(path)) << "third-party test data missing: " << path;
  {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
    ASSERT_EQ(model.skins.size(), 2u);
    EXPECT_EQ(model.skins[0].joints.size(), 43u);
    EXPECT_EQ(model.skins[1].joints, model.skins[0].joints);
  }
  auto roles = ReadRoleMap(std::string(SFSAT_SOURCE_DIR) +
                           "/renderer/avatar/data/robot_expressive_roles.yaml");
  ASSERT_TRUE(roles.ok()) << roles.message();
  std::vector<std::string> warnings;
  auto raw = LoadGltfAvatar(path, &*roles, {}, &warnings);
  ASSERT_TRUE(raw.ok()) << raw.message();
  EXPECT_EQ(raw->skeleton.num_joints(), 43);
  EXPECT_TRUE(raw->skeleton.Validate().ok());
  bool morph_warning = false;
  for (const auto& w : warnings)
    morph_warning |= w.find("morph targets ignored") != std::string::npos;
  EXPECT_TRUE(morph_warning);
  // The armature's scale 100 and -90 deg X rotations are applied: upright,
  // about 4.5 units tall, feet on the ground, centred on the pelvis.
  const Eigen::Vector3f lo = MinCorner(*raw), hi = MaxCorner(*raw);
  EXPECT_NEAR(lo.z(), 0.0f, 1e-5f);
  EXPECT_GT(hi.z() - lo.z(), 3.5f);
  EXPECT_LT(hi.z() - lo.z(), 5.5f);
  EXPECT_GT(hi.z() - lo.z(), 1.2f * (hi.x() - lo.x()));

  GltfLoadOptions options;
  options.target_height_m = 1.75;
  auto robot = LoadGltfAvatar(path, &*roles, options);
  ASSERT_TRUE(robot.ok()) << robot.message();
  const Avatar& a = *robot;
  EXPECT_NEAR(MaxCorner(a).z() - MinCorner(a).z(), 1.75f, 1e-4f);
  EXPECT_NEAR(MinCorner(a).z(), 0.0f, 1e-5f);
  const auto w = a.skeleton.WorldFromJointRest();
  const auto pos = [&](const char* role) {
    const int j = a.skeleton.FindRole(role);
    EXPECT_GE(j, 0) << role;
    return j >= 0 ? w[j].translation : Eigen::Vector3d::Zero().eval();
  };
  EXPECT_NEAR(pos("pelvis").x(), 0, 1e-6);
  EXPECT_NEAR(pos("pelvis").y(), 0, 1e-6);
  EXPECT_GT(pos("head").z(), pos("neck").z());
  EXPECT_GT(pos("neck").z(), pos("pelvis").z());
  EXPECT_GT(pos("pelvis").z(), pos("left_knee").z());
  EXPECT_GT(pos("left_knee").z(), pos("left_ankle").z());
  // Facing +Y after the automatic turn: its left side is at x < 0.
  EXPECT_LT(pos("left_shoulder").x(), 0);
  EXPECT_GT(pos("right_shoulder").x(), 0);
  EXPECT_LT(pos("left_hip").x(), 0);
  // All skinning data valid; all 9 parts present (hands follow the forearms).
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    float sum = 0;
    for (int i = 0; i < kMaxInfluences; ++i) {
      ASSERT_LT(a.mesh.joints[v][i], a.skeleton.num_joints());
      sum += a.mesh.weights[v][i];
    }
    ASSERT_NEAR(sum, 1.0f, 1e-5f);
  }
  std::map<BodyPart, int> parts;
  for (BodyPart p : a.VertexParts()) ++parts[p];
  for (int p = 1; p <= kNumBodyParts; ++p) EXPECT_GT(parts[static_cast<BodyPart>(p)], 10) << p;
  // Colors come from the materials (orange "Main", grey, black), in sRGB.
  bool orange = false;
  for (const auto& c : a.mesh.colors)
    orange |= c.x() > 0.7f && c.y() > 0.45f && c.y() < 0.7f && c.z() < 0.35f;
  EXPECT_TRUE(orange);
}

TEST(GltfIoTest, LoadsRiggedSimpleAndSkinsIt) {
  const std::string path = SharedAvatar("RiggedSimple_blender-reexport.glb");
  ASSERT_TRUE(std::filesystem::exists(path)) << "third-party test data missing: " << path;
  auto roles =
      ReadRoleMap(std::string(SFSAT_SOURCE_DIR) + "/renderer/avatar/data/rigged_simple_roles.yaml");
  ASSERT_TRUE(roles.ok()) << roles.message();
  auto loaded = LoadGltfAvatar(path, &*roles);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  const Avatar& a = *loaded;
  ASSERT_EQ(a.skeleton.num_joints(), 4);
  EXPECT_EQ(a.skeleton.joint(0).name, "Root");
  for (int j = 1; j < 4; ++j) EXPECT_EQ(a.skeleton.joint(j).parent, j - 1);
  // A cylinder of radius 1 standing along +Z, its joints 2.5 apart on its axis.
  const Eigen::Vector3f lo = MinCorner(a), hi = MaxCorner(a);
  EXPECT_NEAR(lo.z(), 0.0f, 1e-5f);
  EXPECT_NEAR(hi.x() - lo.x(), 2.0f, 0.05f);
  EXPECT_NEAR(hi.y() - lo.y(), 2.0f, 0.05f);
  EXPECT_GT(hi.z() - lo.z(), 7.0f);
  const auto w = a.skeleton.WorldFromJointRest();
  for (int j = 1; j < 4; ++j) {
    EXPECT_NEAR((w[j].translation - w[j - 1].translation).norm(), 2.5, 1e-3);
    EXPECT_NEAR(w[j].translation.x(), w[0].translation.x(), 1e-3);
    EXPECT_NEAR(w[j].translation.y(), w[0].translation.y(), 1e-3);
  }
  // Bending the second joint 90 deg moves the top but not the bottom.
  SkeletonPose pose = SkeletonPose::Rest(4);
  pose.local_rotations[1] =
      Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()));
  const auto posed = SkinnedPositions(a, pose);
  int moved_top = 0, top = 0, root_only = 0;
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    const Eigen::Vector3d rest = a.mesh.positions[v].cast<double>();
    if (a.mesh.joints[v][0] == 0 && a.mesh.weights[v][0] == 1.0f) {
      ++root_only;
      EXPECT_LT((posed[v] - rest).norm(), 1e-6) << v;
    }
    if (rest.z() > w[2].translation.z()) {
      ++top;
      moved_top += (posed[v] - rest).norm() > 1.0;
    }
  }
  EXPECT_GT(top, 10);
  EXPECT_GT(root_only, 10);
  EXPECT_EQ(moved_top, top);
}

// ---------------------------------------------------------------------------
// Hostile inputs.

// A minimal glTF with one triangle, written with tinygltf; `skin` adds a skin
// with one joint, `joints_attribute` the JOINTS_0/WEIGHTS_0 attributes; `edit`
// changes the model before it is written.
std::string WriteTinyGltf(const std::string& path, bool skin, bool joints_attribute,
                          const std::function<void(tinygltf::Model*)>& edit = nullptr) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint16_t> joints = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  std::vector<float> weights = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  tinygltf::Buffer buffer;
  const auto append = [&](const void* data, size_t size) {
    const size_t offset = buffer.data.size();
    buffer.data.insert(buffer.data.end(), static_cast<const unsigned char*>(data),
                       static_cast<const unsigned char*>(data) + size);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = size;
    m.bufferViews.push_back(view);
    return static_cast<int>(m.bufferViews.size()) - 1;
  };
  const auto accessor = [&](int view, int component, int type) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = component;
    a.type = type;
    a.count = 3;
    if (type == TINYGLTF_TYPE_VEC3) {
      a.minValues = {0, 0, 0};
      a.maxValues = {1, 1, 0};
    }
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size()) - 1;
  };
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = accessor(append(positions.data(), positions.size() * 4),
                                         TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3);
  if (joints_attribute) {
    prim.attributes["JOINTS_0"] =
        accessor(append(joints.data(), joints.size() * 2), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                 TINYGLTF_TYPE_VEC4);
    prim.attributes["WEIGHTS_0"] = accessor(append(weights.data(), weights.size() * 4),
                                            TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4);
  }
  m.buffers.push_back(buffer);
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);
  tinygltf::Node mesh_node;
  mesh_node.mesh = 0;
  tinygltf::Node joint_node;
  joint_node.name = "only_joint";
  m.nodes = {mesh_node, joint_node};
  tinygltf::Scene scene;
  scene.nodes = {0, 1};
  if (skin) {
    tinygltf::Skin s;
    s.joints = {1};
    m.skins.push_back(s);
    m.nodes[0].skin = 0;
  }
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  if (edit) edit(&m);
  tinygltf::TinyGLTF writer;
  EXPECT_TRUE(writer.WriteGltfSceneToFile(&m, path, true, true, true, false));
  return path;
}

TEST(GltfIoTest, TinySkinnedTriangleLoads) {
  const std::string path = WriteTinyGltf(TmpDir("tiny") + "/skinned.gltf", true, true);
  auto a = LoadGltfAvatar(path, nullptr);
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_EQ(a->mesh.num_triangles(), 1);
  EXPECT_EQ(a->skeleton.num_joints(), 1);
  // glTF (x, y, z) -> sfsat (x, -z, y): the triangle stands in the XZ plane.
  EXPECT_NEAR(MaxCorner(*a).z(), 1.0f, 1e-6f);
  EXPECT_NEAR(MaxCorner(*a).y() - MinCorner(*a).y(), 0.0f, 1e-6f);
}

TEST(GltfIoTest, HostileInputsNameFileAndField) {
  const std::string dir = TmpDir("hostile");
  {
    auto a = LoadGltfAvatar(dir + "/missing.glb", nullptr);
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.message().find("missing.glb: no such file"), std::string::npos) << a.message();
  }
  {  // Truncated .glb.
    const std::string full = dir + "/full.glb";
    ASSERT_TRUE(WriteAvatarGlb(full, DefaultAvatar()).ok());
    std::ifstream in(full, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string truncated = dir + "/truncated.glb";
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
    auto a = LoadGltfAvatar(truncated, nullptr);
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.message().find("truncated.glb: not a valid glTF 2.0 file"), std::string::npos)
        << a.message();
  }
  {  // Not a glTF at all.
    const std::string text = dir + "/notes.glb";
    std::ofstream(text) << "this is not a model\n";
    auto a = LoadGltfAvatar(text, nullptr);
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.message().find("notes.glb: not a valid glTF 2.0 file"), std::string::npos)
        << a.message();
  }
  {  // A glTF without skin.
    const std::string path = WriteTinyGltf(dir + "/no_skin.gltf", false, false);
    auto a = LoadGltfAvatar(path, nullptr);
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.message().find("no_skin.gltf: no skin"), std::string::npos) << a.message();
  }
  {  // Skinned node whose primitive lacks JOINTS_0.
    const std::string path = WriteTinyGltf(dir + "/no_joints.gltf", true, false);
    auto a = LoadGltfAvatar(path, nullptr);
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.message().find("no_joints.gltf: mesh 0 primitive 0: no JOINTS_0 attribute"),
              std::string::npos)
        << a.message();
  }
  {  // Role map naming a joint the file does not have.
    const std::string path = WriteTinyGltf(dir + "/skinned.gltf", true, true);
    RoleMap roles = {{"pelvis", "Hips"}};
    auto a = LoadGltfAvatar(path, &roles);
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.message().find("skinned.gltf"), std::string::npos) << a.message();
    EXPECT_NE(a.message().find("'pelvis'"), std::string::npos) << a.message();
    EXPECT_NE(a.message().find("'Hips'"), std::string::npos) << a.message();
  }
  {  // Bad options.
    GltfLoadOptions options;
    options.unit_scale_m = 0;
    EXPECT_NE(options.Check().message().find("unit_scale_m"), std::string::npos);
  }
  {  // Writing an empty avatar fails with the path.
    Status s = WriteAvatarGlb(dir + "/empty.glb", Avatar());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("empty.glb"), std::string::npos);
  }
}

// A buffer or image URI naming a file outside the glTF file's folder is refused
// before anything is opened, with the field named.
TEST(GltfIoTest, UrisLeavingTheFolderAreRefused) {
  const std::string dir = TmpDir("uris");
  const std::string tiny = WriteTinyGltf(dir + "/tiny.gltf", true, true);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(tiny));
  ASSERT_TRUE(LoadGltfAvatar(tiny, nullptr).ok());
  const std::string path = dir + "/hostile.gltf";
  const auto load_with = [&](const char* list, const std::string& uri) {
    nlohmann::json edited = j;
    if (std::string(list) == "images") edited["images"] = {{{"uri", uri}}};
    if (std::string(list) == "buffers") edited["buffers"][0]["uri"] = uri;
    std::ofstream(path) << edited.dump();
    auto a = LoadGltfAvatar(path, nullptr);
    return a.ok() ? std::string("loaded") : a.message();
  };
  EXPECT_EQ(load_with("buffers", "../../../etc/passwd"),
            path +
                ": field 'buffers[0].uri' '../../../etc/passwd': leaves its folder (a '..' "
                "component)");
  EXPECT_EQ(load_with("buffers", "/etc/passwd"),
            path + ": field 'buffers[0].uri' '/etc/passwd': leaves its folder (an absolute path)");
  // Percent escapes are decoded before the check, as a loader would.
  EXPECT_EQ(load_with("buffers", "%2E%2E/secret.bin"),
            path +
                ": field 'buffers[0].uri' '../secret.bin': leaves its folder (a '..' "
                "component)");
  EXPECT_EQ(load_with("images", "sub/../../skin.png"),
            path +
                ": field 'images[0].uri' 'sub/../../skin.png': leaves its folder (a '..' "
                "component)");
}

// The message of loading the tiny skinned triangle after `edit`.
std::string LoadEditedTinyGltf(const std::string& name,
                               const std::function<void(tinygltf::Model*)>& edit) {
  const std::string path = WriteTinyGltf(TmpDir("limits") + "/" + name, true, true, edit);
  auto a = LoadGltfAvatar(path, nullptr);
  return a.ok() ? "loaded" : a.message();
}

TEST(GltfIoTest, AccessorCountIsCheckedBeforeAllocation) {
  EXPECT_THAT(LoadEditedTinyGltf("huge_count.gltf",
                                 [](tinygltf::Model* m) { m->accessors[0].count = 100000000; }),
              HasSubstr("huge_count.gltf: mesh 0 primitive 0: POSITION (accessor 0): count "
                        "100000000 exceeds the limit of 16777216 elements"));
  EXPECT_THAT(
      LoadEditedTinyGltf("past_end.gltf", [](tinygltf::Model* m) { m->accessors[0].count = 1000; }),
      HasSubstr("past_end.gltf: mesh 0 primitive 0: POSITION (accessor 0): data runs "
                "past the end of its bufferView/buffer (1000 elements of stride 12 "
                "bytes from byte 0, bufferView ends at 36, buffer holds"));
  EXPECT_THAT(LoadEditedTinyGltf("view_past_buffer.gltf",
                                 [](tinygltf::Model* m) {
                                   m->bufferViews[0].byteLength = 1u << 30;
                                   m->accessors[0].count = 1u << 24;
                                 }),
              HasSubstr("view_past_buffer.gltf: mesh 0 primitive 0: POSITION (accessor 0): "
                        "data runs past the end of its bufferView/buffer"));
}

// A skinned primitive whose weights are all 0 would not move with the skeleton
// (a statue): an error naming the accessor and the primitive.
TEST(GltfIoTest, AllSkinWeightsZeroIsAnError) {
  EXPECT_EQ(LoadEditedTinyGltf(
                "zero_weights.gltf",
                [](tinygltf::Model* m) {
                  const tinygltf::BufferView& view = m->bufferViews[m->accessors[2].bufferView];
                  std::fill_n(m->buffers[0].data.begin() + view.byteOffset, view.byteLength, 0);
                }),
            TmpDir("limits") +
                "/zero_weights.gltf: mesh 0 primitive 0: WEIGHTS_0 (accessor 2): the skin "
                "weights of all 3 vertices are 0 (node 0 has a skin the mesh would not follow)");
}

// glTF 1.0 differs in layout: a GLB header of version 1 and a JSON asset.version
// of "1.0" are refused by name.
TEST(GltfIoTest, GltfVersionOneIsRefused) {
  const std::string dir = TmpDir("version");
  const std::string glb = dir + "/v1.glb";
  ASSERT_TRUE(WriteAvatarGlb(glb, DefaultAvatar()).ok());
  {
    std::fstream file(glb, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(4);
    const char version_one[4] = {1, 0, 0, 0};
    file.write(version_one, 4);
  }
  EXPECT_EQ(LoadGltfAvatar(glb, nullptr).message(),
            glb + ": GLB header version 1 is not supported (expected 2: glTF 2.0)");
  const std::string gltf = WriteTinyGltf(dir + "/v1.gltf", true, true,
                                         [](tinygltf::Model* m) { m->asset.version = "1.0"; });
  EXPECT_EQ(LoadGltfAvatar(gltf, nullptr).message(),
            gltf + ": field 'asset.version': glTF 1.0 is not supported (expected 2.x)");
}

// The writer builds the whole file before writing it through a temporary file:
// a folder as the target is refused by name, and the target is never truncated.
TEST(GltfIoTest, WriterRefusesAFolderTarget) {
  const std::string dir = TmpDir("writer");
  EXPECT_EQ(WriteAvatarGlb(dir, DefaultAvatar()).message(),
            dir + ": is a directory, expected the path of the .glb file to write");
  EXPECT_FALSE(std::filesystem::exists(dir + ".tmp"));
}

TEST(GltfIoTest, NodeChainDepthIsBounded) {
  // Below the joint node, a chain of `length` nodes, each the only child of the one before.
  const auto chain = [](int length) {
    return [length](tinygltf::Model* m) {
      for (int i = 0; i < length; ++i) {
        const int index = static_cast<int>(m->nodes.size());
        m->nodes.back().children.push_back(index);
        m->nodes.emplace_back().name = "chain" + std::to_string(i);  // a named node is written
      }
    };
  };
  EXPECT_EQ(LoadEditedTinyGltf("chain_ok.gltf", chain(kMaxGltfNodeDepth - 1)), "loaded");
  EXPECT_THAT(LoadEditedTinyGltf("chain_deep.gltf", chain(20000)),
              HasSubstr("chain_deep.gltf: node 257: lies deeper than 256 nodes below its root"));
}

TEST(GltfIoTest, NodeCycleIsAnError) {
  EXPECT_THAT(LoadEditedTinyGltf("cycle.gltf",
                                 [](tinygltf::Model* m) {
                                   m->nodes.emplace_back().name = "a";
                                   m->nodes.emplace_back().name = "b";
                                   m->nodes[2].children = {3};
                                   m->nodes[3].children = {2};
                                 }),
              HasSubstr("cycle.gltf: node 2: is its own ancestor (cycle)"));
}

TEST(GltfIoTest, JsonNestingIsBounded) {
  const std::string dir = TmpDir("deep_json");
  const std::string path = WriteTinyGltf(dir + "/deep.gltf", true, true);
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const size_t brace = text.find('{');
  ASSERT_NE(brace, std::string::npos);
  text.insert(brace + 1,
              "\"extras\": " + std::string(100000, '[') + std::string(100000, ']') + ",");
  std::ofstream(path, std::ios::binary) << text;
  auto a = LoadGltfAvatar(path, nullptr);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.message(), path + ": JSON nested deeper than 64 levels");
}

}  // namespace
}  // namespace sfsat
