#include "voxprm/scene/gltf_export.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "synthetic_scene.h"
#include "voxprm/core/file_io.h"
#include "voxprm/geometry/mesh_io.h"
#include "voxprm/problem/problem.h"

namespace voxprm {
namespace {

using nlohmann::json;

std::uint32_t u32(const std::string& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

/// The two chunks of a .glb, after checking the container against the glTF 2.0 spec.
struct Glb {
  json doc;
  std::string bin;
};

Glb parseGlb(const std::string& b) {
  Glb g;
  EXPECT_GE(b.size(), 20u);
  EXPECT_EQ(u32(b, 0), 0x46546C67u);  // "glTF"
  EXPECT_EQ(u32(b, 4), 2u);
  EXPECT_EQ(u32(b, 8), b.size());
  const std::uint32_t json_len = u32(b, 12);
  EXPECT_EQ(u32(b, 16), 0x4E4F534Au);  // "JSON"
  EXPECT_EQ(json_len % 4, 0u);
  g.doc = json::parse(b.substr(20, json_len));  // throws on invalid JSON
  std::size_t at = 20 + json_len;
  if (at < b.size()) {
    const std::uint32_t bin_len = u32(b, at);
    EXPECT_EQ(u32(b, at + 4), 0x004E4942u);  // "BIN\0"
    EXPECT_EQ(bin_len % 4, 0u);
    g.bin = b.substr(at + 8, bin_len);
    EXPECT_EQ(at + 8 + bin_len, b.size());
  }
  return g;
}

std::size_t components(const std::string& type) {
  return type == "SCALAR" ? 1 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0;
}

/// Reads accessor i as doubles (float or uint32 components), checking it lies in its view.
std::vector<double> readAccessor(const Glb& g, int i) {
  const json& a = g.doc["accessors"][i];
  const json& v = g.doc["bufferViews"][a["bufferView"].get<int>()];
  const std::size_t n = a["count"].get<std::size_t>() * components(a["type"]);
  const std::size_t offset = v["byteOffset"].get<std::size_t>() + a.value("byteOffset", 0);
  EXPECT_LE(4 * n, v["byteLength"].get<std::size_t>());
  EXPECT_LE(offset + 4 * n, g.bin.size());
  std::vector<double> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (a["componentType"] == 5126) {
      float f;
      std::memcpy(&f, g.bin.data() + offset + 4 * k, 4);
      out[k] = f;
    } else {
      EXPECT_EQ(a["componentType"], 5125);
      out[k] = u32(g.bin, offset + 4 * k);
    }
  }
  return out;
}

const json& nodeNamed(const Glb& g, const std::string& name) {
  for (const json& n : g.doc["nodes"])
    if (n["name"] == name) return n;
  throw std::runtime_error("no node " + name);
}

TEST(GlbExport, ContainerBuffersAndAccessorsAreConsistent) {
  const Scene s = test::syntheticScene();
  const Glb g = parseGlb(glbBytes(s, {.robot_poses = 4}));
  const json& d = g.doc;
  EXPECT_EQ(d["asset"]["version"], "2.0");
  ASSERT_EQ(d["buffers"].size(), 1u);
  EXPECT_EQ(d["buffers"][0]["byteLength"].get<std::size_t>(), g.bin.size());
  for (const json& v : d["bufferViews"]) {
    EXPECT_EQ(v["byteOffset"].get<std::size_t>() % 4, 0u);
    EXPECT_LE(v["byteOffset"].get<std::size_t>() + v["byteLength"].get<std::size_t>(),
              g.bin.size());
  }
  // min / max of every accessor that has them are the component-wise extremes of its data.
  for (std::size_t i = 0; i < d["accessors"].size(); ++i) {
    const json& a = d["accessors"][i];
    const std::vector<double> data = readAccessor(g, static_cast<int>(i));
    if (!a.contains("min")) continue;
    const std::size_t c = components(a["type"]);
    for (std::size_t k = 0; k < c; ++k) {
      double lo = INFINITY, hi = -INFINITY;
      for (std::size_t e = k; e < data.size(); e += c)
        lo = std::min(lo, data[e]), hi = std::max(hi, data[e]);
      EXPECT_EQ(a["min"][k].get<double>(), lo) << "accessor " << i;
      EXPECT_EQ(a["max"][k].get<double>(), hi) << "accessor " << i;
    }
  }
  // Every POSITION accessor has bounds (required by the spec).
  for (const json& m : d["meshes"])
    for (const json& p : m["primitives"])
      EXPECT_TRUE(d["accessors"][p["attributes"]["POSITION"].get<int>()].contains("min"));
}

TEST(GlbExport, MeshesNodesAndPrimitivesMatchTheScene) {
  const Scene s = test::syntheticScene();
  const Glb g = parseGlb(glbBytes(s, {.robot_poses = 4}));
  const json& d = g.doc;

  // World: indexed triangles, the vertices unchanged.
  const json& world = d["meshes"][nodeNamed(g, "world")["mesh"].get<int>()]["primitives"][0];
  EXPECT_EQ(world["mode"], 4);
  const std::vector<double> wp = readAccessor(g, world["attributes"]["POSITION"]);
  ASSERT_EQ(wp.size(), 3 * s.world.vertices.size());
  for (std::size_t i = 0; i < s.world.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(wp[3 * i + k], s.world.vertices[i][k]);
  const std::vector<double> wi = readAccessor(g, world["indices"]);
  ASSERT_EQ(wi.size(), 3 * s.world.size());
  for (std::size_t t = 0; t < s.world.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(wi[3 * t + k], s.world.triangles[t][k]);

  // Robot copies: nodes whose translation / rotation are the poses; all share the robot's
  // POSITION accessor.
  std::vector<Pose> poses = posesAlongPath(s.path, 4);
  const json& path = nodeNamed(g, "path");
  ASSERT_EQ(path["children"].size(), 4u);
  std::set<int> robot_positions;
  auto checkNode = [&](const json& n, const Pose& x) {
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(n["translation"][k].get<double>(), x.p[k]);
    const Quat q(n["rotation"][3].get<double>(), n["rotation"][0].get<double>(),
                 n["rotation"][1].get<double>(), n["rotation"][2].get<double>());
    EXPECT_LT(q.angularDistance(x.q), 1e-12);
    robot_positions.insert(
        d["meshes"][n["mesh"].get<int>()]["primitives"][0]["attributes"]["POSITION"].get<int>());
  };
  for (std::size_t i = 0; i < 4; ++i)
    checkNode(d["nodes"][path["children"][i].get<int>()], poses[i]);
  checkNode(nodeNamed(g, "robot_start"), *s.start);
  checkNode(nodeNamed(g, "robot_goal"), *s.goal);
  EXPECT_EQ(robot_positions.size(), 1u);
  EXPECT_EQ(readAccessor(g, *robot_positions.begin()).size(), 3 * s.robot.vertices.size());

  // Point sets as POINTS with COLOR_0 in linear RGB; the line set as LINES, two vertices each.
  for (const PointSet& p : s.point_sets) {
    const json& prim = d["meshes"][nodeNamed(g, p.name)["mesh"].get<int>()]["primitives"][0];
    EXPECT_EQ(prim["mode"], 0);
    EXPECT_EQ(d["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"],
              p.positions.size());
    const std::vector<double> col = readAccessor(g, prim["attributes"]["COLOR_0"]);
    const std::vector<Rgb8> expect = pointColors(p);
    ASSERT_EQ(col.size(), 3 * expect.size());
    for (std::size_t i = 0; i < expect.size(); ++i) {
      EXPECT_FLOAT_EQ(col[3 * i], srgbToLinear(expect[i].r));
      EXPECT_FLOAT_EQ(col[3 * i + 2], srgbToLinear(expect[i].b));
    }
  }
  const json& lines = d["meshes"][nodeNamed(g, "roadmap")["mesh"].get<int>()]["primitives"][0];
  EXPECT_EQ(lines["mode"], 1);
  const std::vector<double> lp = readAccessor(g, lines["attributes"]["POSITION"]);
  ASSERT_EQ(lp.size(), 6 * s.line_sets[0].segments.size());
  EXPECT_FLOAT_EQ(lp[6 * 2 + 3 + 2], s.line_sets[0].segments[2][1].z());
  EXPECT_EQ(d["extensionsUsed"], json::array({"KHR_materials_unlit"}));
}

TEST(GlbExport, EmptySceneIsAValidFile) {
  const Glb g = parseGlb(glbBytes(Scene{}));
  EXPECT_TRUE(g.bin.empty());
  EXPECT_FALSE(g.doc["scenes"][0].contains("nodes"));  // glTF arrays may not be empty
  EXPECT_FALSE(g.doc.contains("nodes"));
  EXPECT_FALSE(g.doc.contains("buffers"));
}

TEST(GlbExport, SrgbToLinear) {
  EXPECT_DOUBLE_EQ(srgbToLinear(0), 0.0);
  EXPECT_DOUBLE_EQ(srgbToLinear(255), 1.0);
  EXPECT_NEAR(srgbToLinear(10), 10 / 255.0 / 12.92, 1e-15);
  EXPECT_NEAR(srgbToLinear(128), 0.2158605, 1e-6);
}

/// Bounds of the world plus the robot at every pose, computed directly.
Aabb expectedBounds(const Scene& s, const std::vector<Pose>& poses) {
  Aabb box = s.world.bounds();
  for (const Pose& x : poses) {
    const Aabb b = s.robot.transformed(x).bounds();
    box.extend(b.min);
    box.extend(b.max);
  }
  return box;
}

// Independent reader: assimp's glTF 2 importer applies the node transforms; loadMesh must see
// every triangle, placed where the poses put it.
TEST(GlbExport, AssimpReadsTheSameTrianglesBackAtThePoses) {
  const Scene s = test::syntheticScene();
  const auto dir = std::filesystem::path(::testing::TempDir()) / "voxprm_glb_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "scene.glb";
  writeGlb(file, s, {.robot_poses = 3});
  EXPECT_EQ(readFile(file, "glb"), glbBytes(s, {.robot_poses = 3}));
  const LoadedMesh m = loadMesh(file);
  EXPECT_EQ(m.file_triangles, s.world.size() + 5 * s.robot.size());
  std::vector<Pose> poses = posesAlongPath(s.path, 3);
  poses.push_back(*s.start);
  poses.push_back(*s.goal);
  const Aabb expect = expectedBounds(s, poses), got = m.mesh.bounds();
  EXPECT_LT((got.min - expect.min).norm(), 1e-4)
      << got.min.transpose() << " vs " << expect.min.transpose();
  EXPECT_LT((got.max - expect.max).norm(), 1e-4)
      << got.max.transpose() << " vs " << expect.max.transpose();
  // A copy displaced by the robot's own bounds: check one copy on its own.
  Scene one;
  one.robot = s.robot;
  one.start = s.path[3];
  writeGlb(file, one);
  const Aabb b1 = loadMesh(file).mesh.bounds(), e1 = one.robot.transformed(s.path[3]).bounds();
  EXPECT_LT((b1.min - e1.min).norm(), 1e-5);
  EXPECT_LT((b1.max - e1.max).norm(), 1e-5);
}

TEST(GlbExport, EasyProblemRoundTrip) {
  const Problem pb = loadProblem(VOXPRM_DATA_DIR "/omplapp/Easy.cfg");
  const Scene s = sceneFromProblem(pb, readPath(VOXPRM_DATA_DIR "/omplapp/Easy.path"));
  const auto file = std::filesystem::path(::testing::TempDir()) / "voxprm_easy.glb";
  writeGlb(file, s, {.robot_poses = 10});
  const LoadedMesh m = loadMesh(file);
  EXPECT_EQ(m.file_triangles, 174u + 12u * 56u);
  std::vector<Pose> poses = posesAlongPath(s.path, 10);
  poses.push_back(*s.start);
  poses.push_back(*s.goal);
  const Aabb expect = expectedBounds(s, poses), got = m.mesh.bounds();
  EXPECT_LT((got.min - expect.min).norm(), 1e-3);
  EXPECT_LT((got.max - expect.max).norm(), 1e-3);
}

}  // namespace
}  // namespace voxprm
