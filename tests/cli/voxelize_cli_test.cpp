// `voxprm voxelize`: exit codes, one JSON object on stdout, files written, figures equal to the
// library's, and the exact messages for bad options.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "voxprm/problem/problem.h"
#include "voxprm/voxel/voxel_map.h"

#include "cli_runner.h"

namespace voxprm {
namespace {

const std::string kData = VOXPRM_DATA_DIR "/omplapp";

using CliResult = testing::CliRun;

std::filesystem::path scratch() { return testing::scratchDir(); }
CliResult voxelize(const std::string& args) { return testing::runVoxprm("voxelize " + args); }

TEST(VoxelizeCli, CfgJsonMatchesTheLibraryAndWritesFiles) {
  const auto out_dir = scratch() / "easy";
  const CliResult r = voxelize(kData +
                               "/Easy.cfg --resolution 32 --relaxation 4 --threads 2 --npy "
                               "--json --out-dir '" +
                               out_dir.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);  // the whole stdout is one JSON object
  const Problem pb = loadProblem(kData + "/Easy.cfg");
  VoxelConfig cfg;
  cfg.cells_longest_axis = 32;
  cfg.relaxation = 4;
  const VoxelMap map = buildVoxelMap(pb.world, pb.volume_cfg, cfg);
  const auto& g = map.grid();
  EXPECT_EQ(j["kind"], "cfg");
  EXPECT_EQ(j["name"], "Easy");
  EXPECT_EQ(j["grid"]["dims"], nlohmann::json({g.dims().x(), g.dims().y(), g.dims().z()}));
  EXPECT_EQ(j["grid"]["voxel_size_m"].get<double>(), g.voxelSize());
  EXPECT_EQ(j["occupied_voxels"], map.stats().occupied_voxels);
  EXPECT_EQ(j["free_voxels"], map.stats().free_voxels);
  EXPECT_EQ(j["medial_voxels"], map.stats().medial_voxels);
  EXPECT_GT(map.stats().medial_voxels, 0u);
  EXPECT_EQ(j["max_clearance_m"].get<double>(), map.stats().max_clearance_m);
  EXPECT_EQ(j["bytes_per_voxel"].get<double>(), 5.0);
  EXPECT_EQ(j["metric"], "euclidean");
  ASSERT_EQ(j["stages"].size(), 4u);
  EXPECT_EQ(j["stages"][0]["name"], "voxelize");
  ASSERT_EQ(j["files"].size(), 6u);
  for (const auto& f : j["files"])
    EXPECT_TRUE(std::filesystem::is_regular_file(f.get<std::string>())) << f;
  EXPECT_EQ(j["files"][0], (out_dir / "Easy_slice_x.png").string());
  EXPECT_EQ(std::filesystem::file_size(out_dir / "Easy_occupancy.npy") % 64, g.voxelCount() % 64);
}

TEST(VoxelizeCli, MeshFileGridIsPaddedByOneVoxel) {
  const CliResult r = voxelize(kData +
                               "/cubicles_env.dae --resolution 20 --metric chessboard "
                               "--border-obstacle --medial-distance --npy --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "mesh");
  EXPECT_EQ(j["grid"]["dims"][0], 22);  // longest axis: 20 + one voxel each side
  EXPECT_EQ(j["metric"], "chessboard");
  EXPECT_GT(j["border_voxels"].get<int>(), 0);
  EXPECT_EQ(j["occupied_voxels"].get<std::size_t>() + j["free_voxels"].get<std::size_t>(),
            j["grid"]["voxels"].get<std::size_t>());
  // Default output folder: voxprm-out/<name> under the current directory.
  ASSERT_EQ(j["files"].size(), 7u);
  EXPECT_EQ(j["files"][6], "voxprm-out/cubicles_env/cubicles_env_medial_distance.npy");
  EXPECT_EQ(j["stages"].back()["name"], "medial_distance");
  EXPECT_TRUE(std::filesystem::is_regular_file(scratch() /
                                               "voxprm-out/cubicles_env/cubicles_env_slice_z.png"));
}

TEST(VoxelizeCli, TextReport) {
  const CliResult r = voxelize(kData + "/cubicles.cfg --voxel-size 25 --out-dir text");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("grid:      "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" voxels of 25 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("medial:    "), std::string::npos);
  EXPECT_NE(r.out.find("wrote:     text/cubicles_slice_x.png"), std::string::npos) << r.out;
}

TEST(VoxelizeCli, BadOptionsExitTwoWithOneLine) {
  const std::string cfg = kData + "/Easy.cfg ";
  const std::pair<std::string, std::string> cases[] = {
      {"--resolution 0", "voxprm: error: --resolution: must be in 1..4096, got 0\n"},
      {"--voxel-size=-0.5",
       "voxprm: error: --voxel-size: must be a positive number of metres, got -0.5\n"},
      {"--relaxation 27", "voxprm: error: --relaxation: must be in 0..26, got 27\n"},
      {"--metric manhattan",
       "voxprm: error: --metric: unknown metric 'manhattan' (expected euclidean or chessboard)\n"},
      {"--max-memory-mb 0.001 --resolution 64",
       "voxprm: error: voxel map needs 984.4 KiB (64 x 50 x 63 voxels at 5 B per voxel), more "
       "than the memory limit of 1.02 KiB\n"},
  };
  for (const auto& [args, message] : cases) {
    const CliResult r = voxelize(cfg + args + " --json");
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err, message) << args;
    EXPECT_EQ(r.out, "") << args;
  }
  const CliResult missing = voxelize("no_such_world.dae");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err.rfind("voxprm: error: ", 0), 0u) << missing.err;
  EXPECT_NE(missing.err.find("no_such_world.dae"), std::string::npos) << missing.err;
  const CliResult both = voxelize(cfg + "--resolution 8 --voxel-size 3");
  EXPECT_EQ(both.status, 2);
}

}  // namespace
}  // namespace voxprm

namespace voxprm {
namespace {

TEST(VoxelizeCli, SliceAtAWorldCoordinateOfAnyAxis) {
  const auto dir = testing::scratchDir() / "slices";
  const auto r = testing::runVoxprm("voxelize " + testing::quoted(kData + "/Easy.cfg") +
                                    " --resolution 32 --quiet --slice z=-300 --slice x=200"
                                    " --out-dir " +
                                    testing::quoted(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "Easy_slice_z=-300.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "Easy_slice_x=200.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "Easy_slice_y.png"));  // only the asked ones
  const auto bad = testing::runVoxprm("voxelize " + testing::quoted(kData + "/Easy.cfg") +
                                      " --resolution 32 --slice w=1");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err,
            "voxprm: error: --slice: expected AXIS=POSITION such as z=0.4 (axis x, y or z, "
            "position in metres), got 'w=1'\n");
  const auto outside = testing::runVoxprm("voxelize " + testing::quoted(kData + "/Easy.cfg") +
                                          " --resolution 32 --slice z=9");
  EXPECT_EQ(outside.status, 2);
  EXPECT_NE(outside.err.find("--slice z=9: outside the grid"), std::string::npos) << outside.err;
}

}  // namespace
}  // namespace voxprm
