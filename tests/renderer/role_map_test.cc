// Role maps: reading YAML (valid and hostile) and applying them to skeletons.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "renderer/avatar/avatar.h"

namespace sfsat {
namespace {

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/role_map_test";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

Skeleton ThreeJoints() {
  std::vector<Joint> joints(3);
  joints[0].name = "Hips";
  joints[1].name = "Spine";
  joints[1].parent = 0;
  joints[2].name = "LeftUpLeg";
  joints[2].parent = 0;
  return Skeleton(joints);
}

TEST(RoleMapTest, ReadsShippedMaps) {
  for (const char* file : {"robot_expressive_roles.yaml", "rigged_simple_roles.yaml"}) {
    const std::string path = std::string(SFSAT_SOURCE_DIR) + "/renderer/avatar/data/" + file;
    auto roles = ReadRoleMap(path);
    ASSERT_TRUE(roles.ok()) << roles.message();
    EXPECT_EQ(roles->count("pelvis"), 1u) << file;
  }
  auto robot = ReadRoleMap(std::string(SFSAT_SOURCE_DIR) +
                           "/renderer/avatar/data/robot_expressive_roles.yaml");
  ASSERT_TRUE(robot.ok());
  EXPECT_EQ(robot->at("left_elbow"), "LowerArm.L");
  EXPECT_EQ(robot->count("left_toe"), 0u) << "'~' means unmapped";
  EXPECT_EQ(robot->size(), 19u);
}

TEST(RoleMapTest, AppliesAndClearsOtherRoles) {
  Skeleton s = ThreeJoints();
  s.mutable_joints()[1].role = "chest";
  ASSERT_TRUE(ApplyRoleMap({{"pelvis", "Hips"}, {"left_hip", "LeftUpLeg"}}, &s).ok());
  EXPECT_EQ(s.joint(0).role, "pelvis");
  EXPECT_EQ(s.joint(1).role, "");
  EXPECT_EQ(s.joint(2).role, "left_hip");
  EXPECT_EQ(s.FindRole("left_hip"), 2);
}

TEST(RoleMapTest, ApplyNamesMissingJoint) {
  Skeleton s = ThreeJoints();
  Status st = ApplyRoleMap({{"pelvis", "Hips"}, {"left_knee", "LeftLeg"}}, &s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("'left_knee'"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("'LeftLeg'"), std::string::npos) << st.message();
  st = ApplyRoleMap({{"knee", "Hips"}}, &s);
  EXPECT_NE(st.message().find("unknown role 'knee'"), std::string::npos) << st.message();
}

TEST(RoleMapTest, HostileYamlNamesFileAndKey) {
  {
    const std::string path =
        WriteFile("unknown_role.yaml", "pelvis: Hips\nleft_elbo: LeftForeArm\n");
    auto r = ReadRoleMap(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("unknown_role.yaml"), std::string::npos) << r.message();
    EXPECT_NE(r.message().find("key 'left_elbo': unknown role"), std::string::npos) << r.message();
  }
  {
    const std::string path = WriteFile("malformed.yaml", "pelvis: [Hips\n");
    auto r = ReadRoleMap(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("malformed.yaml: malformed YAML"), std::string::npos) << r.message();
  }
  {
    const std::string path =
        WriteFile("deep.yaml", "pelvis: " + std::string(600, '[') + std::string(600, ']') + "\n");
    EXPECT_THAT(ReadRoleMap(path).message(),
                ::testing::StartsWith(path + ": malformed YAML: line 1: nested deeper than"));
  }
  {
    const std::string path = WriteFile("twice.yaml", "pelvis: Hips\npelvis: Root\n");
    EXPECT_EQ(ReadRoleMap(path).message(),
              path + ": line 2: key 'pelvis' is given twice (first at line 1)");
  }
  {
    const std::string path = WriteFile("list.yaml", "- pelvis\n- Hips\n");
    auto r = ReadRoleMap(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("list.yaml: expected a mapping"), std::string::npos) << r.message();
  }
  {
    const std::string path = WriteFile("nested.yaml", "pelvis: {name: Hips}\n");
    auto r = ReadRoleMap(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("key 'pelvis': expected a joint name"), std::string::npos)
        << r.message();
  }
  {
    const std::string path = WriteFile("twice.yaml", "pelvis: Hips\nspine: Hips\n");
    auto r = ReadRoleMap(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("key 'spine': joint 'Hips' already has another role"),
              std::string::npos)
        << r.message();
  }
  {
    auto r = ReadRoleMap(WriteFile("placeholder", "") + ".does_not_exist.yaml");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("does_not_exist.yaml: cannot open"), std::string::npos)
        << r.message();
  }
}

}  // namespace
}  // namespace sfsat
