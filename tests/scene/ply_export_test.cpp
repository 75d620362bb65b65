#include "voxprm/scene/ply_export.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>

#include "synthetic_scene.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/geometry/mesh_io.h"

namespace voxprm {
namespace {

/// An independent reader for the layout plyBytes documents (x y z float, rgb uchar; faces as
/// list uchar int; edges as int int uchar uchar uchar).
struct Ply {
  std::vector<std::string> header;
  std::map<std::string, std::size_t> counts;
  std::vector<std::pair<Vec3f, Rgb8>> vertices;
  std::vector<std::array<std::int32_t, 3>> faces;
  std::vector<std::pair<std::array<std::int32_t, 2>, Rgb8>> edges;
};

template <class T>
T take(const std::string& bytes, std::size_t& at) {
  if (at + sizeof(T) > bytes.size()) throw std::runtime_error("PLY body too short");
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

Ply parsePly(const std::string& bytes) {
  Ply ply;
  const std::size_t end = bytes.find("end_header\n");
  if (end == std::string::npos) throw std::runtime_error("no end_header");
  std::istringstream h(bytes.substr(0, end));
  for (std::string line; std::getline(h, line);) {
    ply.header.push_back(line);
    std::istringstream l(line);
    std::string word, name;
    std::size_t n = 0;
    if (l >> word && word == "element" && l >> name >> n) ply.counts[name] = n;
  }
  const auto count = [&](const char* element) {
    const auto it = ply.counts.find(element);
    return it == ply.counts.end() ? std::size_t{0} : it->second;
  };
  std::size_t at = end + std::strlen("end_header\n");
  for (std::size_t i = 0; i < count("vertex"); ++i) {
    Vec3f p;
    for (int k = 0; k < 3; ++k) p[k] = take<float>(bytes, at);
    Rgb8 c{take<std::uint8_t>(bytes, at), take<std::uint8_t>(bytes, at),
           take<std::uint8_t>(bytes, at)};
    ply.vertices.emplace_back(p, c);
  }
  for (std::size_t i = 0; i < count("face"); ++i) {
    if (take<std::uint8_t>(bytes, at) != 3) throw std::runtime_error("face is not a triangle");
    ply.faces.push_back({take<std::int32_t>(bytes, at), take<std::int32_t>(bytes, at),
                         take<std::int32_t>(bytes, at)});
  }
  for (std::size_t i = 0; i < count("edge"); ++i) {
    std::array<std::int32_t, 2> e{take<std::int32_t>(bytes, at), take<std::int32_t>(bytes, at)};
    Rgb8 c{take<std::uint8_t>(bytes, at), take<std::uint8_t>(bytes, at),
           take<std::uint8_t>(bytes, at)};
    ply.edges.emplace_back(e, c);
  }
  if (at != bytes.size()) throw std::runtime_error("trailing bytes after the PLY body");
  return ply;
}

bool near(const Vec3f& a, const Vec3& b) {
  return (a.cast<double>() - b).norm() < 1e-5 * (1 + b.norm());
}

TEST(PlyExport, HeaderCountsAndBodyMatchTheScene) {
  const Scene s = test::syntheticScene();
  const ExportOptions opts{.robot_poses = 4};
  const std::string bytes = plyBytes(s, opts);
  ASSERT_EQ(bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  const Ply ply = parsePly(bytes);  // also checks that the body has exactly the declared size

  const std::size_t copies = 4 + 2;  // path copies, start, goal
  const std::size_t wv = s.world.vertices.size(), rv = s.robot.vertices.size();
  EXPECT_EQ(ply.counts.at("vertex"), wv + copies * rv + 17 + 5 + 2 * 6);
  EXPECT_EQ(ply.counts.at("face"), s.world.size() + copies * s.robot.size());
  EXPECT_EQ(ply.counts.at("edge"), 6u);

  // World vertices first, unchanged, in the world colour.
  for (std::size_t i = 0; i < wv; ++i) {
    EXPECT_TRUE(near(ply.vertices[i].first, s.world.vertices[i]));
    EXPECT_EQ(ply.vertices[i].second, kWorldColor);
  }
  for (std::size_t t = 0; t < s.world.size(); ++t)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(ply.faces[t][k], static_cast<int>(s.world.triangles[t][k]));

  // Robot copies: the mesh transformed by each pose (path copies, then start, then goal).
  std::vector<Pose> poses = posesAlongPath(s.path, 4);
  poses.push_back(*s.start);
  poses.push_back(*s.goal);
  for (std::size_t c = 0; c < copies; ++c) {
    const std::size_t base = wv + c * rv;
    const Rgb8 color = c < 4 ? kRobotColor : (c == 4 ? kStartColor : kGoalColor);
    for (std::size_t i = 0; i < rv; ++i) {
      EXPECT_TRUE(near(ply.vertices[base + i].first, poses[c].apply(s.robot.vertices[i])));
      EXPECT_EQ(ply.vertices[base + i].second, color);
    }
    const std::size_t face0 = s.world.size() + c * s.robot.size();
    for (std::size_t t = 0; t < s.robot.size(); ++t)
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(ply.faces[face0 + t][k], static_cast<int>(base + s.robot.triangles[t][k]));
  }

  // Points with their resolved colours.
  std::size_t v = wv + copies * rv;
  for (const PointSet& p : s.point_sets) {
    const std::vector<Rgb8> colors = pointColors(p);
    for (std::size_t i = 0; i < p.positions.size(); ++i, ++v) {
      EXPECT_TRUE(near(ply.vertices[v].first, p.positions[i]));
      EXPECT_EQ(ply.vertices[v].second, colors[i]);
    }
  }
  // Edges join the two endpoints of each segment.
  const LineSet& l = s.line_sets[0];
  for (std::size_t i = 0; i < l.segments.size(); ++i) {
    const auto [e, color] = ply.edges[i];
    EXPECT_TRUE(near(ply.vertices[e[0]].first, l.segments[i][0]));
    EXPECT_TRUE(near(ply.vertices[e[1]].first, l.segments[i][1]));
    EXPECT_EQ(color, l.colors[i]);
  }
}

TEST(PlyExport, CommentsNameEveryPart) {
  const Scene s = test::syntheticScene();
  const Ply ply = parsePly(plyBytes(s, {.robot_poses = 2}));
  std::vector<std::string> parts;
  for (const auto& line : ply.header)
    if (line.rfind("comment part ", 0) == 0) parts.push_back(line);
  ASSERT_EQ(parts.size(), 1u + 4u + 2u + 1u);
  EXPECT_EQ(parts[0], "comment part world vertices 0 16 faces 0 24 edges 0 0");
  EXPECT_EQ(parts[1], "comment part robot_path_000 vertices 16 24 faces 24 36 edges 0 0");
  EXPECT_EQ(parts[4], "comment part robot_goal vertices 40 48 faces 60 72 edges 0 0");
  EXPECT_EQ(parts[7], "comment part lines roadmap vertices 70 82 faces 72 72 edges 0 6");
}

TEST(PlyExport, OnlyTheElementsThatHaveEntries) {
  Scene s;
  PointSet p;
  p.name = "p";
  p.positions = {Vec3(1, 2, 3)};
  s.point_sets.push_back(p);
  const Ply ply = parsePly(plyBytes(s));
  EXPECT_EQ(ply.counts.size(), 1u);
  EXPECT_EQ(ply.counts.at("vertex"), 1u);
}

// Independent reader: assimp loads the file back with the same triangles.
TEST(PlyExport, AssimpReadsTheSameTrianglesBack) {
  const Scene s = test::syntheticScene();
  const auto dir = std::filesystem::path(::testing::TempDir()) / "voxprm_ply_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "scene.ply";
  writePly(file, s, {.robot_poses = 3});
  const LoadedMesh m = loadMesh(file);
  EXPECT_EQ(m.file_triangles, s.world.size() + 5 * s.robot.size());
  Aabb expect = s.world.bounds();
  std::vector<Pose> poses = posesAlongPath(s.path, 3);
  poses.push_back(*s.start);
  poses.push_back(*s.goal);
  for (const Pose& x : poses) {
    const Aabb b = s.robot.transformed(x).bounds();
    expect.extend(b.min);
    expect.extend(b.max);
  }
  const Aabb got = m.mesh.bounds();
  EXPECT_LT((got.min - expect.min).norm(), 1e-4);
  EXPECT_LT((got.max - expect.max).norm(), 1e-4);
  EXPECT_EQ(readFile(file, "ply"), plyBytes(s, {.robot_poses = 3}));
}

TEST(PlyExport, UnwritableFileIsAnInputError) {
  try {
    writePly("/nonexistent-dir/x.ply", test::syntheticScene());
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cannot write '/nonexistent-dir/x.ply': ", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace voxprm
