// `voxprm view` end to end: the files it writes and its errors.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "voxprm/core/file_io.h"
#include "voxprm/geometry/mesh_io.h"
#include "voxprm/problem/problem.h"
#include "voxprm/scene/html_viewer.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {
namespace {

const std::string kData = VOXPRM_DATA_DIR "/omplapp";

struct CliRun {
  int status;
  std::string out;  // stdout and stderr
};

CliRun voxprm(const std::string& args) {
  const std::string cmd = std::string("'") + VOXPRM_CLI_PATH + "' " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::string out;
  std::array<char, 4096> buf;
  while (const std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

std::filesystem::path tempDir() {
  auto dir = std::filesystem::path(::testing::TempDir()) / "voxprm_view_cli";
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(ViewCli, JsonReportsTheSceneTheMedialVoxelsAndTheFiles) {
  const auto dir = tempDir();
  const std::string glb = (dir / "j.glb").string();
  const CliRun r = voxprm("view " + kData + "/Easy.cfg --path " + kData + "/Easy.path --glb '" +
                          glb + "' --medial --resolution 32 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scene"], "Easy");
  EXPECT_EQ(j["world_triangles"], 174);
  EXPECT_EQ(j["robot_triangles"], 56);
  EXPECT_EQ(j["path_states"], 40);
  EXPECT_GT(j["medial"]["medial_voxels"].get<int>(), 0);
  ASSERT_EQ(j["files"].size(), 1u);
  EXPECT_EQ(j["files"][0]["path"], glb);
  EXPECT_EQ(j["files"][0]["format"], "glTF binary");
  EXPECT_EQ(j["files"][0]["bytes"].get<std::uintmax_t>(), std::filesystem::file_size(glb));
}

TEST(ViewCli, WritesGlbAndPlyOfEasyWithItsPath) {
  const auto dir = tempDir();
  const CliRun r =
      voxprm("view " + kData + "/Easy.cfg --path " + kData + "/Easy.path --glb '" +
             (dir / "e.glb").string() + "' --ply '" + (dir / "e.ply").string() + "' --poses 3");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("scene 'Easy': world 174 triangles, robot 56 triangles, path 40 states\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("wrote " + (dir / "e.glb").string() + " (glTF binary, "), std::string::npos);
  EXPECT_NE(r.out.find("wrote " + (dir / "e.ply").string() + " (PLY, "), std::string::npos);
  // 3 path copies + start + goal.
  EXPECT_EQ(loadMesh(dir / "e.glb").file_triangles, 174u + 5u * 56u);
  EXPECT_EQ(loadMesh(dir / "e.ply").file_triangles, 174u + 5u * 56u);
  const std::string ply = readFile(dir / "e.ply", "ply");
  EXPECT_NE(ply.find("element face " + std::to_string(174 + 5 * 56) + "\n"), std::string::npos);
}

TEST(ViewCli, MedialVoxelsAsPoints) {
  const auto file = tempDir() / "m.ply";
  const CliRun r =
      voxprm("view " + kData + "/Easy.cfg --medial --border-obstacle --resolution 32 " +
             "--relaxation 4 --poses 0 --ply '" + file.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  // The same map, built here: the cfg's volume, 32 voxels along its longest axis.
  const Problem pb = loadProblem(kData + "/Easy.cfg");
  VoxelConfig cfg;
  cfg.cells_longest_axis = 32;
  cfg.relaxation = 4;
  cfg.border_as_obstacle = true;
  const std::size_t n = buildVoxelMap(pb.world, pb.volume_cfg, cfg).medialVoxels().size();
  ASSERT_GT(n, 0u);
  EXPECT_NE(r.out.find("medial voxels: " + std::to_string(n) + " of 32 x "), std::string::npos)
      << r.out;
  // World 174 triangles: 522 or fewer vertices, then start and goal copies, then the points.
  const std::string ply = readFile(file, "ply");
  const std::size_t at = ply.find("comment part points medial voxels vertices ");
  ASSERT_NE(at, std::string::npos);
  std::size_t begin = 0, end = 0;
  ASSERT_EQ(std::sscanf(ply.c_str() + at, "comment part points medial voxels vertices %zu %zu",
                        &begin, &end),
            2);
  EXPECT_EQ(end - begin, n);
}

TEST(ViewCli, WritesTheViewerWhenBundled) {
  const auto file = tempDir() / "e.html";
  const CliRun r = voxprm("view " + kData + "/Easy.cfg --html '" + file.string() + "'");
  if (!htmlViewerAvailable()) {
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.out,
              "voxprm: error: voxprm was built without the web viewer (npm not found at build "
              "time)\n");
    GTEST_SKIP() << "built without the viewer bundle";
  }
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string page = readFile(file, "page");
  EXPECT_NE(page.find("<title>Easy - voxprm</title>"), std::string::npos);
  EXPECT_NE(page.find("\"path\":null"), std::string::npos);  // no --path given
}

TEST(ViewCli, BadInputExitsTwoWithOneLine) {
  const std::string easy = kData + "/Easy.cfg";
  const std::string out = (tempDir() / "x.glb").string();
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {
           Case{"view " + easy,
                "voxprm: error: view: nothing to write: give --html, --glb and/or --ply\n"},
           Case{"view " + easy + " --glb " + out + " --poses -1",
                "voxprm: error: --poses: must be in 0..10000, got -1\n"},
           Case{"view " + easy + " --glb " + out + " --duration 0",
                "voxprm: error: --duration: must be in (0, 1e6] seconds, got 0\n"},
           Case{"view " + easy + " --glb " + out + " --medial --relaxation 27",
                "voxprm: error: --relaxation: must be in 0..26, got 27\n"},
           Case{"view " + easy + " --glb " + out + " --medial --resolution 0",
                "voxprm: error: --resolution: must be in 2..2048, got 0\n"},
           Case{"view /nonexistent.cfg --glb " + out,
                "voxprm: error: cannot read problem file '/nonexistent.cfg': no such file\n"},
           Case{"view " + easy + " --glb /nonexistent-dir/x.glb",
                "voxprm: error: --glb: cannot write '/nonexistent-dir/x.glb': folder "
                "'/nonexistent-dir' does not exist\n"},
       }) {
    const CliRun r = voxprm(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    // The first line is the scene summary when the problem loaded; the error is last.
    EXPECT_TRUE(r.out.size() >= c.message.size() &&
                r.out.compare(r.out.size() - c.message.size(), c.message.size(), c.message) == 0)
        << c.args << "\n got: " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace voxprm
