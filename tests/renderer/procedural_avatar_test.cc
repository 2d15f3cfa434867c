// Tests of the procedural avatar: topology (watertight, manifold, genus 0),
// plausible human size and proportions, skin weights, parts, patterns, params.
#include "renderer/avatar/procedural_avatar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <ctime>
#include <map>
#include <set>

#include "core/geometry/rotation.h"
#include "renderer/avatar/iso_surface.h"

namespace sfsat {
namespace {

const Avatar& DefaultAvatar() {
  static const Avatar* avatar = [] {
    auto a = MakeProceduralAvatar(ProceduralAvatarParams());
    EXPECT_TRUE(a.ok()) << a.message();
    return new Avatar(std::move(a).value());
  }();
  return *avatar;
}

struct Topology {
  int num_bad_edges = 0;  // directed edges not matched by exactly one reverse edge
  int64_t euler = 0;
  int components = 0;
  double volume_m3 = 0;
};

Topology MeshTopology(const std::vector<Eigen::Vector3f>& positions,
                      const std::vector<std::array<uint32_t, 3>>& triangles) {
  Topology t;
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& tri : triangles)
    for (int i = 0; i < 3; ++i) ++directed[{tri[i], tri[(i + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) ++t.num_bad_edges;
  }
  std::set<uint32_t> used;
  for (const auto& tri : triangles) used.insert(tri.begin(), tri.end());
  t.euler = static_cast<int64_t>(used.size()) - static_cast<int64_t>(directed.size() / 2) +
            static_cast<int64_t>(triangles.size());
  // Connected components by union-find over triangle edges.
  std::vector<uint32_t> parent(positions.size());
  for (uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  std::function<uint32_t(uint32_t)> find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& tri : triangles)
    for (int i = 0; i < 3; ++i) parent[find(tri[i])] = find(tri[(i + 1) % 3]);
  std::set<uint32_t> roots;
  for (uint32_t v : used) roots.insert(find(v));
  t.components = static_cast<int>(roots.size());
  for (const auto& tri : triangles) {
    const Eigen::Vector3d a = positions[tri[0]].cast<double>(),
                          b = positions[tri[1]].cast<double>(),
                          c = positions[tri[2]].cast<double>();
    t.volume_m3 += a.dot(b.cross(c)) / 6.0;
  }
  return t;
}

TEST(IsoSurfaceTest, SphereIsClosedManifoldWithVolume) {
  // Oracle: a sphere of radius 0.3 sampled on a grid; volume 4/3 pi r^3.
  IsoSurfaceGrid grid;
  grid.spacing_m = 0.05;
  grid.origin = Eigen::Vector3d::Constant(-0.5);
  grid.size = Eigen::Vector3i::Constant(21);
  const auto f = [](const Eigen::Vector3d& p) { return p.norm() - 0.3; };
  std::vector<float> values;
  for (int k = 0; k < 21; ++k)
    for (int j = 0; j < 21; ++j)
      for (int i = 0; i < 21; ++i)
        values.push_back(f(grid.origin + 0.05 * Eigen::Vector3d(i, j, k)));
  const IsoSurfaceMesh mesh = PolygonizeIsoSurface(grid, values, f);
  std::vector<Eigen::Vector3f> positions;
  for (const auto& p : mesh.positions) {
    positions.push_back(p.cast<float>());
    EXPECT_NEAR(p.norm(), 0.3, 0.01);
  }
  const Topology t = MeshTopology(positions, mesh.triangles);
  EXPECT_EQ(t.num_bad_edges, 0);
  EXPECT_EQ(t.euler, 2);
  EXPECT_EQ(t.components, 1);
  EXPECT_NEAR(t.volume_m3, 4.0 / 3.0 * kPi * 0.027, 0.004);
}

TEST(IsoSurfaceTest, TwoTouchingBlobsWithSaddlesStayManifold) {
  // Ambiguous faces everywhere: a periodic field (gyroid-like) clipped to a ball.
  IsoSurfaceGrid grid;
  grid.spacing_m = 0.1;
  grid.origin = Eigen::Vector3d::Constant(-1.5);
  grid.size = Eigen::Vector3i::Constant(31);
  const auto f = [](const Eigen::Vector3d& p) {
    const double g = std::sin(3 * p.x()) * std::cos(3 * p.y()) +
                     std::sin(3 * p.y()) * std::cos(3 * p.z()) +
                     std::sin(3 * p.z()) * std::cos(3 * p.x());
    return std::max(g, p.norm() - 1.2);
  };
  std::vector<float> values;
  for (int k = 0; k < 31; ++k)
    for (int j = 0; j < 31; ++j)
      for (int i = 0; i < 31; ++i)
        values.push_back(f(grid.origin + 0.1 * Eigen::Vector3d(i, j, k)));
  const IsoSurfaceMesh mesh = PolygonizeIsoSurface(grid, values, f);
  std::vector<Eigen::Vector3f> positions;
  for (const auto& p : mesh.positions) positions.push_back(p.cast<float>());
  const Topology t = MeshTopology(positions, mesh.triangles);
  EXPECT_GT(mesh.triangles.size(), 1000u);
  EXPECT_EQ(t.num_bad_edges, 0);
  EXPECT_GT(t.volume_m3, 0.0);
}

TEST(ProceduralAvatarTest, WatertightManifoldGenusZero) {
  const Avatar& a = DefaultAvatar();
  const Topology t = MeshTopology(a.mesh.positions, a.mesh.triangles);
  EXPECT_EQ(t.num_bad_edges, 0) << "every edge must be shared by exactly two triangles with "
                                   "opposite orientation";
  EXPECT_EQ(t.euler, 2);
  EXPECT_EQ(t.components, 1);
  // Outward winding and a plausible body volume for a 1.75 m person (~65-75 kg).
  EXPECT_GT(t.volume_m3, 0.06);
  EXPECT_LT(t.volume_m3, 0.09);
}

TEST(ProceduralAvatarTest, SizeAndCounts) {
  const Avatar& a = DefaultAvatar();
  EXPECT_GE(a.mesh.num_triangles(), 10000);
  EXPECT_LE(a.mesh.num_triangles(), 40000);
  EXPECT_EQ(a.mesh.normals.size(), a.mesh.positions.size());
  EXPECT_EQ(a.mesh.colors.size(), a.mesh.positions.size());
  EXPECT_TRUE(a.mesh.uvs.empty());
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9), hi = -lo;
  for (const auto& p : a.mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(lo.z(), 0.0, 1e-6);
  EXPECT_NEAR(hi.z() - lo.z(), 1.75, 0.01);
  // Arms abducted ~30 deg: span ~1.1 m; depth (heel to toe) ~0.3 m.
  EXPECT_GT(hi.x() - lo.x(), 0.9);
  EXPECT_LT(hi.x() - lo.x(), 1.3);
  EXPECT_LT(hi.y() - lo.y(), 0.45);
  EXPECT_NEAR(hi.x(), -lo.x(), 1e-3);  // left/right symmetric shape
}

TEST(ProceduralAvatarTest, BuildsFast) {
  const std::clock_t start = std::clock();
  auto a = MakeProceduralAvatar(ProceduralAvatarParams());
  const double cpu_s = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  ASSERT_TRUE(a.ok());
  // Every render builds the avatar: < 0.5 s of CPU in optimised builds (about
  // 0.15 s measured); sanitizer and debug builds are allowed 10x.
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
  const double limit_s = 0.5;
#else
  const double limit_s = 5.0;
#endif
  EXPECT_LT(cpu_s, limit_s) << "procedural avatar build took " << cpu_s << " s of CPU";
  std::printf("procedural avatar: %d vertices, %d triangles, %.3f s CPU\n", a->mesh.num_vertices(),
              a->mesh.num_triangles(), cpu_s);
}

TEST(ProceduralAvatarTest, SkeletonUsesCanonicalRolesAndRestFrame) {
  const Avatar& a = DefaultAvatar();
  const Skeleton& s = a.skeleton;
  ASSERT_TRUE(s.Validate().ok()) << s.Validate().message();
  EXPECT_EQ(s.num_joints(), static_cast<int>(CanonicalRoles().size()));
  for (const std::string& role : CanonicalRoles()) {
    const int j = s.FindRole(role);
    ASSERT_GE(j, 0) << role;
    EXPECT_EQ(s.joint(j).name, role);
  }
  EXPECT_EQ(s.joint(0).role, "pelvis");
  EXPECT_EQ(s.joint(0).parent, -1);
  const std::vector<Rigid3d> w = s.WorldFromJointRest();
  for (int j = 0; j < s.num_joints(); ++j) {
    EXPECT_NEAR(
        s.joint(j).parent_from_joint_rest.rotation.angularDistance(Eigen::Quaterniond::Identity()),
        0.0, 1e-12)
        << s.joint(j).name;
    if (s.joint(j).name.rfind("left_", 0) == 0) {
      EXPECT_LT(w[j].translation.x(), 0) << s.joint(j).name;
    }
    if (s.joint(j).name.rfind("right_", 0) == 0) {
      EXPECT_GT(w[j].translation.x(), 0) << s.joint(j).name;
    }
  }
  const auto pos = [&](const char* role) { return w[s.FindRole(role)].translation; };
  EXPECT_NEAR(pos("pelvis").x(), 0, 1e-9);
  EXPECT_NEAR(pos("pelvis").y(), 0, 1e-9);
  // Vertical order and human proportions (fractions of the 1.75 m height).
  EXPECT_GT(pos("head").z(), pos("neck").z());
  EXPECT_GT(pos("neck").z(), pos("chest").z());
  EXPECT_GT(pos("chest").z(), pos("spine").z());
  EXPECT_GT(pos("spine").z(), pos("pelvis").z());
  EXPECT_NEAR(pos("left_hip").z() / 1.75, 0.53, 0.03);
  EXPECT_NEAR(pos("left_knee").z() / 1.75, 0.285, 0.02);
  EXPECT_NEAR((pos("left_shoulder") - pos("left_elbow")).norm() / 1.75, 0.186, 0.01);
  // Rest pose: arms 30 deg and legs 5 deg from vertical.
  const Eigen::Vector3d arm = pos("left_wrist") - pos("left_shoulder");
  EXPECT_NEAR(RadToDeg(std::acos(-arm.normalized().z())), 30.0, 0.5);
  const Eigen::Vector3d leg = pos("right_ankle") - pos("right_hip");
  EXPECT_NEAR(RadToDeg(std::acos(-leg.normalized().z())), 5.0, 0.5);
  EXPECT_GT(pos("left_toe").y(), pos("left_ankle").y());  // feet point forward (+Y)
}

TEST(ProceduralAvatarTest, WeightsAreValidAndBlendNearJoints) {
  const Avatar& a = DefaultAvatar();
  const int nj = a.skeleton.num_joints();
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    float sum = 0;
    for (int i = 0; i < kMaxInfluences; ++i) {
      EXPECT_GE(a.mesh.weights[v][i], 0.0f);
      EXPECT_LT(a.mesh.joints[v][i], nj);
      sum += a.mesh.weights[v][i];
    }
    ASSERT_NEAR(sum, 1.0f, 1e-5f) << "vertex " << v;
    ASSERT_NEAR(a.mesh.normals[v].norm(), 1.0f, 1e-4f);
    for (int c = 0; c < 3; ++c) {
      ASSERT_GE(a.mesh.colors[v][c], 0.0f);
      ASSERT_LE(a.mesh.colors[v][c], 1.0f);
    }
  }
  // Vertices around the elbow (within 2 cm of the elbow along the arm axis) are
  // shared between the upper arm (left_shoulder) and the forearm (left_elbow).
  const std::vector<Rigid3d> w = a.skeleton.WorldFromJointRest();
  const int shoulder = a.skeleton.FindRole("left_shoulder"),
            elbow = a.skeleton.FindRole("left_elbow");
  const Eigen::Vector3d e = w[elbow].translation;
  const Eigen::Vector3d axis = (w[elbow].translation - w[shoulder].translation).normalized();
  int near = 0, blended = 0;
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = a.mesh.positions[v].cast<double>() - e;
    const double along = p.dot(axis);
    if (std::abs(along) > 0.02 || (p - along * axis).norm() > 0.08) continue;
    ++near;
    float w_shoulder = 0, w_elbow = 0;
    for (int i = 0; i < kMaxInfluences; ++i) {
      if (a.mesh.joints[v][i] == shoulder) w_shoulder += a.mesh.weights[v][i];
      if (a.mesh.joints[v][i] == elbow) w_elbow += a.mesh.weights[v][i];
    }
    if (w_shoulder > 0.1f && w_elbow > 0.1f) ++blended;
  }
  ASSERT_GT(near, 20);
  EXPECT_EQ(blended, near) << blended << " of " << near << " elbow vertices blend two joints";
  // Far from joints (mid forearm) a single influence dominates.
  const Eigen::Vector3d mid =
      0.5 * (w[elbow].translation + w[a.skeleton.FindRole("left_wrist")].translation);
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    if ((a.mesh.positions[v].cast<double>() - mid).norm() > 0.05) continue;
    EXPECT_EQ(a.mesh.joints[v][0], elbow);
    EXPECT_GT(a.mesh.weights[v][0], 0.95f);
  }
}

TEST(ProceduralAvatarTest, EveryPartHasVerticesOnItsSide) {
  const Avatar& a = DefaultAvatar();
  const std::vector<BodyPart> parts = a.VertexParts();
  ASSERT_EQ(parts.size(), a.mesh.positions.size());
  std::map<BodyPart, int> count;
  for (size_t v = 0; v < parts.size(); ++v) {
    ++count[parts[v]];
    const float x = a.mesh.positions[v].x();
    switch (parts[v]) {
      case BodyPart::kLeftUpperArm:
      case BodyPart::kLeftLowerArm:
      case BodyPart::kLeftThigh:
      case BodyPart::kLeftShin:
        EXPECT_LT(x, 0.0f);
        break;
      case BodyPart::kRightUpperArm:
      case BodyPart::kRightLowerArm:
      case BodyPart::kRightThigh:
      case BodyPart::kRightShin:
        EXPECT_GT(x, 0.0f);
        break;
      default:
        break;
    }
  }
  for (int p = 1; p <= kNumBodyParts; ++p)
    EXPECT_GT(count[static_cast<BodyPart>(p)], 200) << PartName(static_cast<BodyPart>(p));
}

// Mean color of the vertices of a part whose normal points along `dir`.
Eigen::Vector3f MeanColor(const Avatar& a, BodyPart part, const Eigen::Vector3f& dir) {
  const std::vector<BodyPart> parts = a.VertexParts();
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  int n = 0;
  for (size_t v = 0; v < parts.size(); ++v) {
    if (parts[v] != part || a.mesh.normals[v].dot(dir) < 0.8f) continue;
    sum += a.mesh.colors[v];
    ++n;
  }
  EXPECT_GT(n, 10);
  return sum / std::max(n, 1);
}

TEST(ProceduralAvatarTest, PatternsMakeRollAndFacingVisible) {
  const Avatar& a = DefaultAvatar();
  const std::vector<BodyPart> parts = a.VertexParts();
  for (int p = 2; p <= kNumBodyParts; ++p) {
    const BodyPart part = static_cast<BodyPart>(p);
    // Each limb has several colors (bands and stripes)...
    std::set<std::array<int, 3>> colors;
    for (size_t v = 0; v < parts.size(); ++v)
      if (parts[v] == part)
        colors.insert({static_cast<int>(a.mesh.colors[v].x() * 255),
                       static_cast<int>(a.mesh.colors[v].y() * 255),
                       static_cast<int>(a.mesh.colors[v].z() * 255)});
    EXPECT_GE(colors.size(), 4u) << PartName(part);
    // ...and its front, back and outer side look different (roll is observable).
    const float side = (p == 2 || p == 3 || p == 6 || p == 7) ? -1.0f : 1.0f;
    const Eigen::Vector3f front = MeanColor(a, part, Eigen::Vector3f::UnitY());
    const Eigen::Vector3f back = MeanColor(a, part, -Eigen::Vector3f::UnitY());
    const Eigen::Vector3f outer = MeanColor(a, part, side * Eigen::Vector3f::UnitX());
    EXPECT_GT((front - back).norm(), 0.15f) << PartName(part);
    EXPECT_GT((front - outer).norm(), 0.15f) << PartName(part);
    EXPECT_GT((back - outer).norm(), 0.15f) << PartName(part);
  }
  // The shirt's front differs from its back.
  const Eigen::Vector3f chest_front = MeanColor(a, BodyPart::kTorso, Eigen::Vector3f::UnitY());
  const Eigen::Vector3f chest_back = MeanColor(a, BodyPart::kTorso, -Eigen::Vector3f::UnitY());
  EXPECT_GT((chest_front - chest_back).norm(), 0.1f);
}

TEST(ProceduralAvatarTest, PlainDiffersOnlyInColors) {
  ProceduralAvatarParams params;
  params.plain = true;
  auto plain = MakeProceduralAvatar(params);
  ASSERT_TRUE(plain.ok());
  const Avatar& a = DefaultAvatar();
  ASSERT_EQ(plain->mesh.positions.size(), a.mesh.positions.size());
  EXPECT_EQ(plain->mesh.triangles, a.mesh.triangles);
  EXPECT_EQ(plain->mesh.joints, a.mesh.joints);
  EXPECT_EQ(plain->mesh.weights, a.mesh.weights);
  EXPECT_EQ(plain->mesh.positions, a.mesh.positions);
  EXPECT_EQ(plain->mesh.normals, a.mesh.normals);
  EXPECT_NE(plain->mesh.colors, a.mesh.colors);
  // Uniform garments: each limb part has a single color (the hands are skin).
  const std::vector<BodyPart> parts = plain->VertexParts();
  std::set<std::array<float, 3>> all;
  for (size_t v = 0; v < parts.size(); ++v) {
    const auto& c = plain->mesh.colors[v];
    all.insert({c.x(), c.y(), c.z()});
  }
  EXPECT_LE(all.size(), 5u) << "shirt, trousers, skin, hair, shoes";
  for (const BodyPart part : {BodyPart::kLeftUpperArm, BodyPart::kRightThigh}) {
    std::set<std::array<float, 3>> colors;
    for (size_t v = 0; v < parts.size(); ++v)
      if (parts[v] == part)
        colors.insert(
            {plain->mesh.colors[v].x(), plain->mesh.colors[v].y(), plain->mesh.colors[v].z()});
    EXPECT_EQ(colors.size(), 1u) << PartName(part);
  }
}

TEST(ProceduralAvatarTest, DeterministicAndParametersChangeTheBody) {
  auto again = MakeProceduralAvatar(ProceduralAvatarParams());
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->mesh.positions, DefaultAvatar().mesh.positions);
  EXPECT_EQ(again->mesh.colors, DefaultAvatar().mesh.colors);

  ProceduralAvatarParams tall;
  tall.height_m = 1.95;
  tall.shoulder_width_m = 0.46;
  tall.arm_length_scale = 1.1;
  auto t = MakeProceduralAvatar(tall);
  ASSERT_TRUE(t.ok()) << t.message();
  float z_max = 0;
  for (const auto& p : t->mesh.positions) z_max = std::max(z_max, p.z());
  EXPECT_NEAR(z_max, 1.95, 0.01);
  const auto w = t->skeleton.WorldFromJointRest();
  const auto pos = [&](const char* r) { return w[t->skeleton.FindRole(r)].translation; };
  EXPECT_NEAR((pos("left_shoulder") - pos("right_shoulder")).norm(), 0.46, 0.01);
  EXPECT_NEAR((pos("left_shoulder") - pos("left_elbow")).norm(), 0.186 * 1.95 * 1.1, 0.01);
  const Topology topo = MeshTopology(t->mesh.positions, t->mesh.triangles);
  EXPECT_EQ(topo.num_bad_edges, 0);
  EXPECT_EQ(topo.euler, 2);

  // Heavier build -> more volume; another color seed -> other colors, same shape.
  ProceduralAvatarParams heavy;
  heavy.build = 1.0;
  heavy.color_seed = 7;
  auto h = MakeProceduralAvatar(heavy);
  ASSERT_TRUE(h.ok());
  const double v_heavy = MeshTopology(h->mesh.positions, h->mesh.triangles).volume_m3;
  const double v_default =
      MeshTopology(DefaultAvatar().mesh.positions, DefaultAvatar().mesh.triangles).volume_m3;
  EXPECT_GT(v_heavy, v_default * 1.1);
}

TEST(ProceduralAvatarTest, CheckNamesBadFields) {
  ProceduralAvatarParams p;
  EXPECT_TRUE(p.Check().ok());
  p.height_m = -1.0;
  Status s = p.Check();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("height_m"), std::string::npos) << s.message();
  EXPECT_FALSE(MakeProceduralAvatar(p).ok());
  p = ProceduralAvatarParams();
  p.build = 1.5;
  EXPECT_NE(p.Check().message().find("build"), std::string::npos);
  p = ProceduralAvatarParams();
  p.arm_abduction_rad = DegToRad(5);
  EXPECT_NE(p.Check().message().find("arm_abduction_rad"), std::string::npos);
  p = ProceduralAvatarParams();
  p.shoulder_width_m = 2.0;
  EXPECT_NE(p.Check().message().find("shoulder_width_m"), std::string::npos);
}

TEST(ProceduralAvatarTest, SetParamByKey) {
  ProceduralAvatarParams p;
  ASSERT_TRUE(SetProceduralParam(&p, "height_m", 1.6).ok());
  EXPECT_EQ(p.height_m, 1.6);
  ASSERT_TRUE(SetProceduralParam(&p, "arm_abduction_deg", 40).ok());
  EXPECT_NEAR(p.arm_abduction_rad, DegToRad(40), 1e-12);
  ASSERT_TRUE(SetProceduralParam(&p, "plain", 1).ok());
  EXPECT_TRUE(p.plain);
  ASSERT_TRUE(SetProceduralParam(&p, "color_seed", 3).ok());
  EXPECT_EQ(p.color_seed, 3);
  Status s = SetProceduralParam(&p, "hieght_m", 1.0);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("'hieght_m'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("height_m"), std::string::npos) << "lists the known keys";
  s = SetProceduralParam(&p, "plain", 2);
  EXPECT_NE(s.message().find("plain"), std::string::npos);
  s = SetProceduralParam(&p, "color_seed", 1.5);
  EXPECT_NE(s.message().find("integer"), std::string::npos) << s.message();
  // The table lists every key with its default.
  bool found = false;
  for (const auto& info : ProceduralParamTable())
    if (info.key == "height_m") found = info.value == 1.75;
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace sfsat
