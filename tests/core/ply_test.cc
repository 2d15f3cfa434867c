#include "core/io/ply.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

namespace sfsat {
namespace {

namespace fs = std::filesystem;

std::string TestDir(const std::string& name) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/ply_test/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A unit cube: 8 vertices, 12 triangles, with every attribute.
PlyMesh Cube() {
  PlyMesh mesh;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f p((i & 1) ? 0.5f : -0.5f, (i & 2) ? 0.5f : -0.5f,
                            (i & 4) ? 1.25f : 0.125f);
    mesh.positions.push_back(p);
    mesh.normals.push_back(p.normalized());
    mesh.colors.push_back({static_cast<uint8_t>(30 * i), static_cast<uint8_t>(255 - i), 7});
    mesh.labels.push_back(i % 3 == 0 ? -1 : i);
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

void ExpectSame(const PlyMesh& a, const PlyMesh& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t i = 0; i < a.positions.size(); ++i) EXPECT_EQ(a.positions[i], b.positions[i]);
  EXPECT_EQ(a.normals.size(), b.normals.size());
  for (size_t i = 0; i < a.normals.size() && i < b.normals.size(); ++i)
    EXPECT_EQ(a.normals[i], b.normals[i]);
  EXPECT_EQ(a.colors, b.colors);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.triangles, b.triangles);
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

TEST(PlyTest, BinaryAndAsciiRoundTrip) {
  const std::string dir = TestDir("round_trip");
  const PlyMesh cube = Cube();
  for (bool binary : {true, false}) {
    const std::string path = dir + (binary ? "/cube_binary.ply" : "/cube_ascii.ply");
    PlyWriteOptions options;
    options.binary = binary;
    options.comments = {"unit test cube"};
    ASSERT_TRUE(WritePly(path, cube, options).ok());
    auto read = ReadPly(path);
    ASSERT_TRUE(read.ok()) << read.message();
    ExpectSame(cube, *read);
  }
  // Standard element and property names, as MeshLab / Open3D / CloudCompare expect.
  const std::string header = ReadBytes(dir + "/cube_binary.ply").substr(0, 400);
  for (const char* line :
       {"ply\nformat binary_little_endian 1.0\n", "element vertex 8\n", "property float x\n",
        "property float nx\n", "property uchar red\n", "property int part\n", "element face 12\n",
        "property list uchar int vertex_indices\n", "end_header\n"}) {
    EXPECT_NE(header.find(line), std::string::npos) << line;
  }
  // Binary size is exactly the header plus the packed records.
  const std::string bytes = ReadBytes(dir + "/cube_binary.ply");
  const size_t body = bytes.size() - (bytes.find("end_header\n") + 11);
  EXPECT_EQ(body, 8u * (12 + 12 + 3 + 4) + 12u * (1 + 12));
}

TEST(PlyTest, PointCloudAndCustomLabelName) {
  const std::string dir = TestDir("points");
  PlyMesh points;
  points.positions = {{1, 2, 3}, {-1, 0.5f, 1e-3f}};
  points.labels = {4, 9};
  PlyWriteOptions options;
  options.label_property = "label";
  options.binary = false;
  ASSERT_TRUE(WritePly(dir + "/p.ply", points, options).ok());
  auto read = ReadPly(dir + "/p.ply");
  ASSERT_TRUE(read.ok()) << read.message();
  ExpectSame(points, *read);
  EXPECT_TRUE(read->triangles.empty());
  EXPECT_EQ(ReadBytes(dir + "/p.ply").find("element face"), std::string::npos);
  PlyReadOptions only_part;
  only_part.label_properties = {"part"};
  auto unlabeled = ReadPly(dir + "/p.ply", only_part);
  ASSERT_TRUE(unlabeled.ok());
  EXPECT_TRUE(unlabeled->labels.empty());
}

TEST(PlyTest, ReadsOtherToolsFiles) {
  // Extra properties and elements, double coordinates, float colors, quads, CRLF.
  const std::string dir = TestDir("foreign");
  WriteBytes(dir + "/f.ply",
             "ply\r\nformat ascii 1.0\r\ncomment from elsewhere\r\nobj_info x\r\n"
             "element vertex 4\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
             "property float quality\r\nproperty float red\r\nproperty float green\r\nproperty "
             "float blue\r\n"
             "element face 1\r\nproperty list uint8 int32 vertex_index\r\nproperty uchar flags\r\n"
             "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\nend_header\r\n"
             "0 0 0 0.5 1 0 0\r\n1 0 0 0.5 0 1 0\r\n1 1 0 0.5 0 0 1\r\n0 1 0 0.5 1 1 1\r\n"
             "4 0 1 2 3 9\r\n0 1\r\n");
  auto read = ReadPly(dir + "/f.ply");
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(read->num_vertices(), 4);
  ASSERT_EQ(read->num_triangles(), 2);
  EXPECT_EQ(read->triangles[0], (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(read->triangles[1], (std::array<int, 3>{0, 2, 3}));
  EXPECT_EQ(read->colors[1], (std::array<uint8_t, 3>{0, 255, 0}));
  EXPECT_TRUE(read->normals.empty());
  EXPECT_TRUE(read->labels.empty());
}

TEST(PlyTest, ReadsBigEndian) {
  const std::string dir = TestDir("big_endian");
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nproperty short part\nend_header\n";
  auto be_float = [&](float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int s = 24; s >= 0; s -= 8) bytes.push_back(static_cast<char>((u >> s) & 0xff));
  };
  be_float(1.5f);
  be_float(-2.0f);
  be_float(0.25f);
  bytes.push_back(static_cast<char>(0xff));  // short -2
  bytes.push_back(static_cast<char>(0xfe));
  WriteBytes(dir + "/be.ply", bytes);
  auto read = ReadPly(dir + "/be.ply");
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(read->positions[0], Eigen::Vector3f(1.5f, -2.0f, 0.25f));
  EXPECT_EQ(read->labels, std::vector<int>{-2});
}

class PlyHostileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TestDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    path_ = dir_ + "/cube.ply";
    ASSERT_TRUE(WritePly(path_, Cube()).ok());
    ascii_path_ = dir_ + "/cube_ascii.ply";
    PlyWriteOptions ascii;
    ascii.binary = false;
    ASSERT_TRUE(WritePly(ascii_path_, Cube(), ascii).ok());
  }
  std::string Error(const std::string& path) {
    auto read = ReadPly(path);
    EXPECT_FALSE(read.ok());
    return read.message();
  }
  std::string dir_, path_, ascii_path_;
};

TEST_F(PlyHostileTest, TruncatedBinary) {
  const std::string bytes = ReadBytes(path_);
  WriteBytes(path_, bytes.substr(0, bytes.size() - 5));
  const std::string message = Error(path_);
  EXPECT_NE(message.find(path_ + ": truncated file"), std::string::npos) << message;
  EXPECT_NE(message.find("face 11"), std::string::npos) << message;
}

TEST_F(PlyHostileTest, TruncatedAsciiAndHeader) {
  std::string text = ReadBytes(ascii_path_);
  WriteBytes(ascii_path_, text.substr(0, text.size() - 8));
  EXPECT_NE(Error(ascii_path_).find(": truncated file"), std::string::npos) << Error(ascii_path_);
  WriteBytes(ascii_path_, text.substr(0, text.find("end_header")));
  EXPECT_NE(Error(ascii_path_).find(ascii_path_ + ": truncated header (no 'end_header')"),
            std::string::npos);
  // A huge declared count cannot allocate its way to a crash.
  std::string huge = ReadBytes(path_);
  huge.replace(huge.find("element vertex 8"), 16, "element vertex 900000000000");
  WriteBytes(path_, huge);
  EXPECT_NE(Error(path_).find("declares 900000000000 entries but the file is too short"),
            std::string::npos)
      << Error(path_);
}

// An element without properties and a huge count is refused before the body is
// read, in both formats (stepping through its entries would take as long as the
// count says).
TEST_F(PlyHostileTest, ElementWithoutProperties) {
  for (const std::string& path : {path_, ascii_path_}) {
    std::string bytes = ReadBytes(path);
    bytes.insert(bytes.find("end_header"), "element nothing 9000000000000000000\n");
    WriteBytes(path, bytes);
    EXPECT_EQ(Error(path), path +
                               ": element 'nothing' declares 9000000000000000000 entries but "
                               "no properties; expected at least one property");
  }
}

// Binary counts are compared with the bytes the file holds: a face count one
// beyond what the data can hold fails before any face is read.
TEST_F(PlyHostileTest, BinaryCountsAgainstFileSize) {
  std::string bytes = ReadBytes(path_);
  bytes.replace(bytes.find("element face 12"), 15, "element face 4000000");
  WriteBytes(path_, bytes);
  EXPECT_EQ(Error(path_), path_ +
                              ": truncated file: element 'face' declares 4000000 entries but "
                              "the file is too short");
}

TEST_F(PlyHostileTest, WrongMagic) {
  std::string bytes = ReadBytes(path_);
  bytes[0] = 'P';
  WriteBytes(path_, bytes);
  EXPECT_NE(Error(path_).find(path_ + ": not a PLY file"), std::string::npos);
  WriteBytes(path_, "");
  EXPECT_NE(Error(path_).find("not a PLY file"), std::string::npos);
  EXPECT_NE(Error(dir_ + "/absent.ply").find("absent.ply: cannot open"), std::string::npos);
}

TEST_F(PlyHostileTest, BadProperty) {
  std::string bytes = ReadBytes(path_);
  bytes.replace(bytes.find("property float y"), 16, "property flaot y");
  WriteBytes(path_, bytes);
  EXPECT_NE(Error(path_).find(path_ + ": header line 6: bad property type 'flaot'"),
            std::string::npos)
      << Error(path_);
  bytes = ReadBytes(ascii_path_);
  bytes.replace(bytes.find("property float z"), 16, "property float w");
  WriteBytes(ascii_path_, bytes);
  EXPECT_NE(Error(ascii_path_).find("vertex element lacks x, y or z"), std::string::npos);
  bytes = ReadBytes(ascii_path_);
  bytes.replace(bytes.find("format ascii 1.0"), 16, "format text 1.0 ");
  WriteBytes(ascii_path_, bytes);
  EXPECT_NE(Error(ascii_path_).find("unknown format 'text'"), std::string::npos)
      << Error(ascii_path_);
}

TEST_F(PlyHostileTest, BadAsciiNumber) {
  std::string text = ReadBytes(ascii_path_);
  const size_t body = text.find("end_header\n") + 11;
  text.replace(body, 1, "x");
  WriteBytes(ascii_path_, text);
  const std::string message = Error(ascii_path_);
  EXPECT_NE(message.find("expected a number for vertex 0 property 'x'"), std::string::npos)
      << message;
}

TEST_F(PlyHostileTest, FaceIndexOutOfRange) {
  std::string text = ReadBytes(ascii_path_);
  const size_t last_face = text.rfind("3 ");
  text.replace(last_face, std::string::npos, "3 1 8 5\n");
  WriteBytes(ascii_path_, text);
  const std::string message = Error(ascii_path_);
  EXPECT_NE(message.find(ascii_path_ + ": face 11: vertex index 8 out of range [0, 8)"),
            std::string::npos)
      << message;
}

TEST(PlyTest, WriterRejectsInconsistentMeshes) {
  const std::string dir = TestDir("writer");
  PlyMesh mesh = Cube();
  mesh.labels.pop_back();
  EXPECT_NE(WritePly(dir + "/x.ply", mesh).message().find("7 labels for 8 vertices"),
            std::string::npos);
  mesh = Cube();
  mesh.triangles[3][1] = 8;
  EXPECT_NE(WritePly(dir + "/x.ply", mesh).message().find("face 3 uses vertex 8"),
            std::string::npos);
  PlyWriteOptions options;
  options.label_property = "red";
  EXPECT_NE(WritePly(dir + "/x.ply", Cube(), options).message().find("reserved"),
            std::string::npos);
}

}  // namespace
}  // namespace sfsat
