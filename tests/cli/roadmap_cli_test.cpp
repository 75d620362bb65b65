// `voxprm roadmap build` and `voxprm query`: the same seed writes the same file whatever the
// thread count, a query's path starts and ends at the query poses and passes the 10x finer
// check, --queries answers each line (exit 1 when some are unsolved), --grow saves the grown
// roadmap, and another problem, a damaged file or bad input exit 2 with their exact message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_runner.h"
#include "voxprm/collision/collision_checker.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/file_io.h"
#include "voxprm/problem/problem.h"
#include "voxprm/problem/roadmap_file.h"

namespace voxprm {
namespace {

using testing::CliRun;
using testing::quoted;
using testing::runVoxprm;

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";
std::filesystem::path scratch() { return testing::scratchDir(); }

std::string poseArgs(const Pose& x) {
  std::ostringstream s;
  s << std::setprecision(17) << x.p.x() << ' ' << x.p.y() << ' ' << x.p.z() << ' ' << x.q.x() << ' '
    << x.q.y() << ' ' << x.q.z() << ' ' << x.q.w();
  return s.str();
}

/// Easy's roadmap, built once for the whole file (seed 2, 2 threads, a coarse voxel map).
const std::filesystem::path& easyMap() {
  static const std::filesystem::path file = [] {
    const auto f = scratch() / "easy.vxr";
    const CliRun r = runVoxprm("roadmap build " + quoted(kData / "Easy.cfg") + " --out " +
                               quoted(f) + " --samples 1500 --resolution 64 --seed 2 --json");
    EXPECT_EQ(r.status, 0) << r.err << r.out;
    return f;
  }();
  return file;
}

const Problem& easy() {
  static const Problem pb = loadProblem(kData / "Easy.cfg");
  return pb;
}

void expectValidPath(const std::filesystem::path& file, const Pose& start, const Pose& goal) {
  const Problem& pb = easy();
  const std::vector<Pose> path = readPath(file);
  ASSERT_GE(path.size(), 2u);
  // Written at full precision: the path starts and ends at the poses given.
  EXPECT_EQ(path.front().p, start.p);
  EXPECT_EQ(path.back().p, goal.p);
  EXPECT_NEAR(std::abs(path.front().q.dot(start.q)), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(path.back().q.dot(goal.q)), 1.0, 1e-12);
  const MeshChecker checker(pb.robot, pb.world, Se3Space(pb.bounds));
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_TRUE(checker.isValid(path[i])) << "state " << i;
    if (i > 0) {
      EXPECT_TRUE(checker.checkMotion(path[i - 1], path[i], 0.1)) << "motion " << i;
    }
  }
}

TEST(RoadmapCli, BuildReportsTheRoadmapAndTheSameSeedWritesTheSameFile) {
  const auto a = scratch() / "a.vxr", b = scratch() / "b.vxr";
  const std::string common = "roadmap build " + quoted(kData / "Easy.cfg") +
                             " --samples 320 --resolution 48 --seed 5 --cycles 2 ";
  const CliRun ra = runVoxprm(common + "--threads 2 --json --out " + quoted(a));
  const CliRun rb = runVoxprm(common + "--threads 1 --out " + quoted(b));
  ASSERT_EQ(ra.status, 0) << ra.err;
  ASSERT_EQ(rb.status, 0) << rb.err;
  EXPECT_EQ(readFile(a, "a"), readFile(b, "b"));
  const auto j = nlohmann::json::parse(ra.out);
  EXPECT_EQ(j["problem"], "Easy");
  EXPECT_EQ(j["samples"], 320);
  EXPECT_EQ(j["voxel_map"], true);
  const RoadmapFile c = readRoadmapFile(a);
  EXPECT_EQ(j["roadmap_vertices"].get<std::size_t>(), c.poses.size());
  EXPECT_EQ(j["roadmap_edges"].get<std::size_t>(), c.edges.size());
  EXPECT_EQ(j["vertices"], j["roadmap_vertices"]);  // the old names, for one release
  EXPECT_EQ(j["edges"], j["roadmap_edges"]);
  EXPECT_EQ(j["batches"], 10);
  EXPECT_GT(j["motion_checks"].get<std::uint64_t>(), 0u);
  EXPECT_GE(j["state_checks"].get<std::uint64_t>(),
            j["sampler_validity_checks"].get<std::uint64_t>());
  EXPECT_EQ(c.cfg_path, std::filesystem::absolute(kData / "Easy.cfg").lexically_normal().string());
  EXPECT_EQ(j["file_bytes"].get<std::uintmax_t>(), std::filesystem::file_size(a));
  EXPECT_NE(rb.out.find("Easy: prm roadmap with the voxel sampler, seed 5, 1 thread(s)\n"),
            std::string::npos)
      << rb.out;
  EXPECT_NE(rb.out.find(" vertices, "), std::string::npos);
  EXPECT_NE(rb.out.find("written to " + b.string() + " ("), std::string::npos) << rb.out;

  const CliRun info = runVoxprm("roadmap info " + quoted(a) + " --json");
  ASSERT_EQ(info.status, 0) << info.err;
  const auto ji = nlohmann::json::parse(info.out);
  EXPECT_EQ(ji["roadmap_vertices"].get<std::size_t>(), c.poses.size());
  EXPECT_EQ(ji["roadmap_edges"].get<std::size_t>(), c.edges.size());
  EXPECT_EQ(ji["vertices"], ji["roadmap_vertices"]);
  EXPECT_EQ(ji["samples"], 320);
  EXPECT_EQ(ji["version"], kRoadmapFileVersion);
  EXPECT_EQ(ji["cycles"], 2.0);
  EXPECT_EQ(ji["landmarks"], RoadmapPlanner::kDefaultLandmarks);
  EXPECT_EQ(j["cycles"], 2.0);
  EXPECT_GT(j["cycle_edges"].get<std::size_t>(), 0u);  // and the same file with 1 or 2 threads
}

TEST(RoadmapCli, QueryTheCfgsStartAndGoalWritesAValidPath) {
  const Problem& pb = easy();
  const auto out = scratch() / "q.path";
  // No --cfg: the problem is the cfg stored in the file.
  const CliRun r = runVoxprm("query " + quoted(easyMap()) + " --start " + poseArgs(pb.start) +
                             " --goal " + poseArgs(pb.goal) + " --grow --time-limit " +
                             testing::scaledSeconds(10) + " --out " + quoted(out) + " --json");
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["queries"].size(), 1u);
  EXPECT_EQ(j["queries"][0]["status"], "solved");
  EXPECT_EQ(j["solved"], 1);
  const auto& q = j["queries"][0];
  EXPECT_EQ(q["path_states"].get<std::size_t>(), readPath(out).size());
  EXPECT_EQ(q["time_s"], q["total_s"]);  // the old name, for one release
  // The query's own checks: start and goal, their connections, the path's re-validation.
  EXPECT_GE(q["state_checks"].get<std::uint64_t>(), 2u);
  EXPECT_GE(q["motion_checks"].get<std::uint64_t>(), q["connection_checks"].get<std::uint64_t>());
  EXPECT_EQ(q["roadmap_vertices"], j["roadmap_vertices"]);
  expectValidPath(out, pb.start, pb.goal);
}

TEST(RoadmapCli, QueriesFileAnswersEachLineAndExitsOneWhenSomeAreUnsolved) {
  const Problem& pb = easy();
  const auto file = scratch() / "queries.txt";
  const Pose inside{Vec3(1e4, 0, 0), Quat::Identity()};  // out of bounds
  writeFileAtomic(file, "# start, goal\n" + poseArgs(pb.start) + " " + poseArgs(pb.goal) + "\n\n" +
                            poseArgs(pb.goal) + " " + poseArgs(pb.start) + "\n" + poseArgs(inside) +
                            " " + poseArgs(pb.goal) + "\n");
  const auto dir = scratch() / "paths";
  const CliRun r = runVoxprm("query " + quoted(easyMap()) + " --cfg " + quoted(kData / "Easy.cfg") +
                             " --queries " + quoted(file) + " --grow --time-limit " +
                             testing::scaledSeconds(10) + " --out " + quoted(dir));
  EXPECT_EQ(r.status, 1) << r.err << r.out;
  EXPECT_NE(r.out.find("query 1 (line 2): solved in "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("query 2 (line 4): solved in "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("query 3 (line 5): invalid start (start pose is invalid: out of bounds)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("2 of 3 solved; median "), std::string::npos) << r.out;
  expectValidPath(dir / "query_1.path", pb.start, pb.goal);
  expectValidPath(dir / "query_2.path", pb.goal, pb.start);
  EXPECT_FALSE(std::filesystem::exists(dir / "query_3.path"));
}

TEST(RoadmapCli, GrowSavesTheGrownRoadmap) {
  // A tiny roadmap that cannot answer Easy's query: --grow grows it and saves it again.
  const auto f = scratch() / "tiny.vxr";
  const CliRun b = runVoxprm("roadmap build " + quoted(kData / "Easy.cfg") + " --out " + quoted(f) +
                             " --samples 32 --resolution 48 --seed 9");
  ASSERT_EQ(b.status, 0) << b.err;
  const Problem& pb = easy();
  const std::string q = "query " + quoted(f) + " --start " + poseArgs(pb.start) + " --goal " +
                        poseArgs(pb.goal) + " --json";
  const CliRun no = runVoxprm(q);
  if (no.status == 0) GTEST_SKIP() << "32 samples happened to connect Easy";
  EXPECT_EQ(no.status, 1) << no.err;
  EXPECT_EQ(nlohmann::json::parse(no.out)["queries"][0]["status"], "disconnected");
  EXPECT_EQ(readRoadmapFile(f).samples_drawn, 32u);  // not saved without --grow
  const CliRun yes = runVoxprm(q + " --grow");
  ASSERT_EQ(yes.status, 0) << yes.err << yes.out;
  const auto j = nlohmann::json::parse(yes.out);
  EXPECT_EQ(j["grew"], true);
  const RoadmapFile grown = readRoadmapFile(f);
  EXPECT_EQ(grown.samples_drawn, 32u * (1 + j["queries"][0]["batches_added"].get<std::uint64_t>()));
  EXPECT_EQ(grown.poses.size(), j["roadmap_vertices"].get<std::size_t>());
  EXPECT_EQ(grown.edges.size(), j["roadmap_edges"].get<std::size_t>());
}

TEST(RoadmapCli, AnotherProblemOrADamagedFileIsRefused) {
  const Problem& pb = easy();
  const std::string query = " --start " + poseArgs(pb.start) + " --goal " + poseArgs(pb.goal);
  const CliRun other =
      runVoxprm("query " + quoted(easyMap()) + " --cfg " + quoted(kData / "cubicles.cfg") + query);
  EXPECT_EQ(other.status, 2);
  const Problem cubicles = loadProblem(kData / "cubicles.cfg");
  char expected[256];
  std::snprintf(expected, sizeof expected,
                "voxprm: error: %s: built for a different world mesh (hash 0x%016llx != "
                "0x%016llx)\n",
                easyMap().string().c_str(), static_cast<unsigned long long>(meshHash(pb.world)),
                static_cast<unsigned long long>(meshHash(cubicles.world)));
  EXPECT_EQ(other.err, expected);

  const auto broken = scratch() / "broken.vxr";
  std::string bytes = readFile(easyMap(), "map");
  bytes[bytes.size() / 3] ^= 1;
  writeFileAtomic(broken, bytes);
  const CliRun corrupt = runVoxprm("query " + quoted(broken) + query);
  EXPECT_EQ(corrupt.status, 2);
  EXPECT_EQ(corrupt.err,
            "voxprm: error: " + broken.string() + ": corrupt roadmap file (checksum mismatch)\n");
}

TEST(RoadmapCli, BadInputExitsTwoWithItsMessage) {
  const Problem& pb = easy();
  const std::string map = quoted(easyMap());
  auto err = [](const CliRun& r) {
    EXPECT_EQ(r.status, 2) << r.out;
    return r.err;
  };
  EXPECT_EQ(err(runVoxprm("query " + map)),
            "voxprm: error: no query: give --start and --goal (7 numbers each) or --queries "
            "FILE\n");
  EXPECT_EQ(err(runVoxprm("query " + map + " --start " + poseArgs(pb.start) +
                          " --goal 270 160 -400 0 0 0 2")),
            "voxprm: error: --goal: quaternion (qx qy qz qw) must have unit length, got norm 2\n");
  const auto bad = scratch() / "bad_queries.txt";
  writeFileAtomic(bad, poseArgs(pb.start) + " 1 2 3\n");
  EXPECT_EQ(err(runVoxprm("query " + map + " --queries " + quoted(bad))),
            "voxprm: error: " + bad.string() +
                ":1: expected 14 numbers (start x y z qx qy qz qw, goal x y z qx qy qz qw), got "
                "10\n");
  const Pose out_of_bounds{Vec3(1e4, 0, 0), Quat::Identity()};
  EXPECT_EQ(err(runVoxprm("query " + map + " --start " + poseArgs(out_of_bounds) + " --goal " +
                          poseArgs(pb.goal))),
            "voxprm: error: --start: start pose is invalid: out of bounds\n");
  EXPECT_EQ(err(runVoxprm("roadmap build " + quoted(kData / "Easy.cfg") + " --out x.vxr " +
                          "--samples 0")),
            "voxprm: error: --samples: must be in 1..4294967295, got 0\n");
  EXPECT_EQ(err(runVoxprm("roadmap build " + quoted(kData / "Easy.cfg") + " --out x.vxr " +
                          "--rotation-weight -3")),
            "voxprm: error: --rotation-weight: must be a finite number >= 0, got -3\n");
  EXPECT_EQ(err(runVoxprm("roadmap build " + quoted(kData / "Easy.cfg") + " --out x.vxr " +
                          "--cycles 0.5")),
            "voxprm: error: --cycles: must be 0 or a finite number >= 1, got 0.5\n");
  EXPECT_EQ(err(runVoxprm("roadmap build " + quoted(kData / "Easy.cfg") + " --out x.vxr " +
                          "--cycle-checks 0")),
            "voxprm: error: --cycle-checks: must be in 1..1000, got 0\n");
  const auto missing = scratch() / "missing.vxr";
  EXPECT_EQ(err(runVoxprm("query " + quoted(missing) + " --start " + poseArgs(pb.start) +
                          " --goal " + poseArgs(pb.goal))),
            "voxprm: error: cannot read roadmap file '" + missing.string() + "': no such file\n");
}

// --quiet is accepted after the nested subcommand too, and silences its progress output.
TEST(RoadmapCli, QuietAfterTheNestedSubcommand) {
  const auto f = scratch() / "quiet.vxr";
  const CliRun r = runVoxprm("roadmap build " + quoted(kData / "Easy.cfg") + " --out " + quoted(f) +
                             " --samples 32 --resolution 32 -q --json");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(std::filesystem::exists(f));
}

}  // namespace
}  // namespace voxprm
