#include "voxprm/geometry/mesh_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "../support/input_error.h"
#include "voxprm/core/error.h"

namespace voxprm {
namespace {

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";

LoadedMesh fromText(std::string_view text, const std::string& ext) {
  return loadMeshFromMemory(std::as_bytes(std::span(text.data(), text.size())), ext, "mem." + ext);
}

using testing::messageOf;

// Triangle counts checked independently: the sum of <triangles count=...> in the .dae files
// (Easy_env: 176 of which 2 have zero area; cubicles_env: 626 of which 16).
struct BundledMesh {
  const char* file;
  std::size_t file_triangles;
  std::size_t degenerate;
};

void PrintTo(const BundledMesh& m, std::ostream* os) { *os << m.file; }

class BundledMeshTest : public ::testing::TestWithParam<BundledMesh> {};

TEST_P(BundledMeshTest, LoadsWithExpectedTriangleCount) {
  const auto& c = GetParam();
  const LoadedMesh m = loadMesh(kData / c.file);
  EXPECT_EQ(m.file_triangles, c.file_triangles);
  EXPECT_EQ(m.degenerate_dropped, c.degenerate);
  EXPECT_EQ(m.mesh.size(), c.file_triangles - c.degenerate);
  EXPECT_FALSE(m.mesh.bounds().empty());
  for (const auto& t : m.mesh.triangles) {
    for (auto i : t) ASSERT_LT(i, m.mesh.vertices.size());
    const auto [a, b, cc] = m.mesh.corners(&t - m.mesh.triangles.data());
    ASSERT_FALSE(isDegenerate(a, b, cc));
  }
}

INSTANTIATE_TEST_SUITE_P(OmplApp, BundledMeshTest,
                         ::testing::Values(BundledMesh{"Easy_env.dae", 176, 2},
                                           BundledMesh{"Easy_robot.dae", 56, 0},
                                           BundledMesh{"cubicles_env.dae", 626, 16},
                                           BundledMesh{"cubicles_robot.dae", 40, 0},
                                           BundledMesh{"bugtrap_robot.dae", 264, 0},
                                           BundledMesh{"bugtrap_env.dae", 5212, 0},
                                           BundledMesh{"alpha_robot.dae", 2016, 0},
                                           BundledMesh{"Apartment_env.dae", 37114, 178}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// OMPL.app's frame: the Z-up COLLADA root rotation (x,y,z) -> (x,z,-y) is applied, which is why
// the environment's box equals the cfg volume (negative z for Easy).
TEST(MeshIo, EnvironmentBoxEqualsCfgVolume) {
  const Aabb easy = loadMesh(kData / "Easy_env.dae").mesh.bounds();
  EXPECT_NEAR(easy.min.x(), 14.4604492188, 1e-4);
  EXPECT_NEAR(easy.min.y(), -24.25, 1e-4);
  EXPECT_NEAR(easy.min.z(), -504.855102539, 1e-4);
  EXPECT_NEAR(easy.max.x(), 457.960449219, 1e-4);
  EXPECT_NEAR(easy.max.y(), 321.25, 1e-4);
  EXPECT_NEAR(easy.max.z(), -72.8550872803, 1e-4);
  const Aabb cub = loadMesh(kData / "cubicles_env.dae").mesh.bounds();
  EXPECT_NEAR(cub.min.x(), -508.88, 0.01);
  EXPECT_NEAR(cub.max.y(), 531.87, 0.01);
  EXPECT_NEAR(cub.max.z(), 101.0, 0.01);
  // Apartment's cfg volume is the box rounded outwards by at most 0.4.
  const Aabb apt = loadMesh(kData / "Apartment_env.dae").mesh.bounds();
  const Vec3 vmin(-73.76, -179.59, -0.03), vmax(295.77, 168.26, 90.39);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(apt.min[i], vmin[i], 0.01);
    EXPECT_NEAR(apt.max[i], vmax[i], 0.4);
  }
}

TEST(MeshIo, VertexMeanIsOmplAppReferencePoint) {
  // The Easy robot is centred so that the cfg's start (270, 160, -200) places it in the open:
  // the mean of its 112 vertices (2 instances x 56 joined vertices) is computed in float.
  const LoadedMesh r = loadMesh(kData / "Easy_robot.dae");
  EXPECT_EQ(r.mean_vertex_count, r.mesh.vertices.size());
  Vec3 mean = Vec3::Zero();
  for (const auto& v : r.mesh.vertices) mean += v;
  mean /= static_cast<double>(r.mesh.vertices.size());
  EXPECT_NEAR((mean - r.vertex_mean).norm(), 0.0, 1e-3);  // float accumulation vs double
}

constexpr std::string_view kTetraObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

TEST(MeshIo, ReadsObjStlPlyOff) {
  const LoadedMesh obj = fromText(kTetraObj, "obj");
  EXPECT_EQ(obj.mesh.size(), 4u);
  const Aabb b = obj.mesh.bounds();
  EXPECT_EQ(b.min, Vec3(0, 0, 0));
  EXPECT_EQ(b.max, Vec3(1, 1, 1));

  const LoadedMesh stl = fromText(
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 2 0 0\nvertex 0 3 0\n"
      "endloop\nendfacet\nendsolid t\n",
      "stl");
  EXPECT_EQ(stl.mesh.size(), 1u);
  EXPECT_EQ(stl.mesh.bounds().max, Vec3(2, 3, 0));

  const LoadedMesh ply = fromText(
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 1 2\n",
      "ply");
  EXPECT_EQ(ply.mesh.size(), 3u);  // the quad is triangulated

  const LoadedMesh off = fromText(
      "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "off");
  EXPECT_EQ(off.mesh.size(), 4u);
}

// Binary STL and PLY of one triangle; every shorter prefix is reported as truncated (assimp 5.2
// alone crashes on a truncated binary PLY and calls a truncated binary STL an unknown format).
std::string binaryStl(std::uint32_t declared) {
  std::string s(80, '\0');
  s.append(reinterpret_cast<const char*>(&declared), 4);
  const float rec[12] = {0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0};
  s.append(reinterpret_cast<const char*>(rec), sizeof rec);
  s.append(2, '\0');
  return s;
}

std::string binaryPly() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 2, 0, 0, 0, 3, 0};
  s.append(reinterpret_cast<const char*>(v), sizeof v);
  s.push_back('\3');
  const std::int32_t f[3] = {0, 1, 2};
  s.append(reinterpret_cast<const char*>(f), sizeof f);
  return s;
}

TEST(MeshIo, TruncatedBinaryStlAndPlyAreReported) {
  EXPECT_EQ(fromText(binaryStl(1), "stl").mesh.size(), 1u);
  EXPECT_EQ(fromText(binaryPly(), "ply").mesh.size(), 1u);
  EXPECT_EQ(messageOf([] { (void)fromText(binaryStl(1000), "stl"); }),
            "mesh file 'mem.stl' is truncated: the 1000 triangles its binary STL header declares "
            "need at least 50084 bytes, the file has 134");
  const std::string ply = binaryPly();
  EXPECT_EQ(messageOf([&] { (void)fromText(ply.substr(0, ply.size() - 1), "ply"); }),
            "mesh file 'mem.ply' is truncated: the 1 'face' elements its binary PLY header "
            "declares need at least " +
                std::to_string(ply.size()) + " bytes, the file has " +
                std::to_string(ply.size() - 1));
  const std::string stl = binaryStl(1);
  for (std::size_t n = 1; n < stl.size(); ++n)
    EXPECT_THAT(messageOf([&] { (void)fromText(stl.substr(0, n), "stl"); }),
                ::testing::HasSubstr("mem.stl"))
        << n;
  for (std::size_t n = ply.find("end_header") + 11; n < ply.size(); ++n)
    EXPECT_THAT(messageOf([&] { (void)fromText(ply.substr(0, n), "ply"); }),
                ::testing::StartsWith("mesh file 'mem.ply' is truncated: "))
        << n;
}

TEST(MeshIo, DropsAndCountsDegenerateTriangles) {
  const LoadedMesh m = fromText("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n",
                                "obj");  // second is collinear
  EXPECT_EQ(m.file_triangles, 2u);
  EXPECT_EQ(m.degenerate_dropped, 1u);
  EXPECT_EQ(m.mesh.size(), 1u);
}

TEST(MeshIo, ErrorsNameTheFile) {
  EXPECT_EQ(messageOf([] { (void)loadMesh("/nonexistent/robot.obj"); }),
            "cannot read mesh file '/nonexistent/robot.obj': no such file");
  EXPECT_EQ(messageOf([] { (void)loadMesh(kData); }),
            "cannot read mesh file '" + kData.string() + "': it is a directory");
  EXPECT_EQ(messageOf([] { (void)fromText("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "obj"); }),
            "mesh file 'mem.obj' has only degenerate triangles (1)");
  EXPECT_THAT(messageOf([] { (void)fromText("this is not a mesh at all", "stl"); }),
              ::testing::StartsWith("cannot read mesh file 'mem.stl': "));
  EXPECT_THAT(messageOf([] { (void)fromText("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj"); }),
              ::testing::StartsWith("mesh file 'mem.obj' has a non-finite vertex"));
  // assimp 5.2's PLY reader flags this file's mesh as polygons without one, and its Triangulate
  // step then aborted the process (found by fuzz/mesh_voxelize; the fuzzer's last two bytes
  // are its settings).
  {
    std::ifstream in(VOXPRM_DATA_DIR
                     "/../fuzz/corpus/mesh_voxelize/ply_polygon_flag_without_polygons",
                     std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    ASSERT_GT(bytes.size(), 2u);
    const std::string file = bytes.substr(0, bytes.size() - 2);
    try {
      const LoadedMesh m =
          loadMeshFromMemory(std::as_bytes(std::span(file.data(), file.size())), "ply", "mem.ply");
      EXPECT_FALSE(m.mesh.empty());
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("'mem.ply'"));
    }
  }
  // assimp 5.2 loops forever on this 25-byte file (found by fuzz/mesh_voxelize).
  EXPECT_EQ(messageOf([] { (void)fromText("ply\nformat ascii 1.0\nelem", "ply"); }),
            "mesh file 'mem.ply' is a PLY file whose header has no 'end_header'");
}

TEST(MeshIo, EmptySceneIsAnError) {
  const auto dir = std::filesystem::temp_directory_path() / "voxprm_mesh_io_test";
  std::filesystem::create_directories(dir);
  const auto f = dir / "points.obj";
  std::ofstream(f) << "v 0 0 0\nv 1 0 0\n";
  const std::string msg = messageOf([&] { (void)loadMesh(f); });
  EXPECT_TRUE(msg == "mesh file '" + f.string() + "' has no meshes" ||
              msg == "mesh file '" + f.string() + "' has no triangles" ||
              msg.rfind("cannot read mesh file '" + f.string() + "': ", 0) == 0)
      << msg;
}

}  // namespace
}  // namespace voxprm
