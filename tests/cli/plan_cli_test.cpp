// `voxprm plan`: solves Easy and writes a path that is valid at 10x finer resolution, the JSON
// report is complete and consistent, the same seed gives the same path, no solution exits 1,
// and bad options exit 2 with their exact message.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "voxprm/collision/collision_checker.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/file_io.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"

#include "../support/input_error.h"
#include "cli_runner.h"
#include "enclosed_problem.h"

namespace voxprm {
namespace {

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";

using PlanRun = testing::CliRun;
using testing::quoted;

std::filesystem::path scratch() { return testing::scratchDir(); }
PlanRun plan(const std::string& args) { return testing::runVoxprm("plan " + args); }

const std::string kEasy = quoted(kData / "Easy.cfg");

std::string samplerList() {
  std::string s;
  for (const auto& n : samplerNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

TEST(PlanCli, EasySolvesAndWritesAPathValidAtTenTimesFinerResolution) {
  const auto out = scratch() / "easy.path";
  const PlanRun r = plan(kEasy + " --seed 3 --time-limit 60 --out " + quoted(out) + " --json");
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"problem", "planner", "sampler", "seed", "threads", "solved", "time_s",
                          "preprocess_s", "state_checks", "roadmap_vertices", "roadmap_edges",
                          "path_length", "path_states", "certified_states", "certified_motions",
                          "fcl_calls", "medial_voxels", "triangle_checks", "skipped_states"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"motion_checks", "samples", "sampler_calls", "solve_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  // The old names, for one release (README.md, "Changes").
  EXPECT_EQ(j["collision_checks"], j["state_checks"]);
  EXPECT_EQ(j["fcl_checks"], j["fcl_calls"]);
  EXPECT_EQ(j["problem"], "Easy");
  EXPECT_EQ(j["planner"], "portfolio");
  EXPECT_EQ(j["sampler"], "voxel");  // the default
  EXPECT_GT(j["medial_voxels"].get<int>(), 0);
  // Certified states and triangle verdicts are decided without FCL: an in-bounds state check
  // is one of the three.
  EXPECT_GT(j["certified_states"].get<std::int64_t>(), 0);
  EXPECT_GT(j["triangle_checks"].get<std::int64_t>(), 0);
  EXPECT_GT(j["skipped_states"].get<std::int64_t>(), 0);  // not state checks: not counted there
  EXPECT_GE(j["state_checks"].get<std::int64_t>(), j["fcl_calls"].get<std::int64_t>() +
                                                       j["certified_states"].get<std::int64_t>() +
                                                       j["triangle_checks"].get<std::int64_t>());
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["solved"], true);
  EXPECT_EQ(j["time_limit_s"], 60.0);
  EXPECT_GT(j["time_s"].get<double>(), 0.0);
  EXPECT_LE(j["preprocess_s"].get<double>(), j["time_s"].get<double>());
  EXPECT_GT(j["state_checks"].get<int>(), 0);
  // The whole run's checks: the solve's sampler checks are among them.
  EXPECT_GE(j["state_checks"].get<std::int64_t>(),
            j["sampler_validity_checks"].get<std::int64_t>());
  // The default planner's RRT-Connect draws half of its targets uniformly, not from the sampler.
  EXPECT_GE(j["samples"].get<std::int64_t>(), j["sampler_calls"].get<std::int64_t>());
  EXPECT_GE(j["roadmap_vertices"].get<int>(), 2);
  EXPECT_GE(j["roadmap_edges"].get<int>(), 1);

  const Problem pb = loadProblem(kData / "Easy.cfg");
  const std::vector<Pose> path = readPath(out);
  ASSERT_EQ(static_cast<int>(path.size()), j["path_states"].get<int>());
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front().p, pb.start.p);
  EXPECT_EQ(path.back().p, pb.goal.p);
  const Se3Space space(pb.bounds);
  const MeshChecker checker(pb.robot, pb.world, space);
  double length = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_TRUE(checker.isValid(path[i])) << "state " << i;
    if (i == 0) continue;
    EXPECT_TRUE(checker.checkMotion(path[i - 1], path[i], 0.1)) << "motion " << i;
    length += space.distance(path[i - 1], path[i]);
  }
  EXPECT_NEAR(length, j["path_length"].get<double>(), 1e-9 * length);
}

TEST(PlanCli, SameSeedSamePathFileAndHumanSummary) {
  const auto a = scratch() / "a.path", b = scratch() / "b.path", c = scratch() / "c.path";
  const std::string common = kEasy + " --planner lazyprm --seed 11 --out ";
  const PlanRun ra = plan(common + quoted(a) + " --threads 2");
  const PlanRun rb = plan(common + quoted(b) + " --threads 2");
  const PlanRun rc = plan(common + quoted(c) + " --threads 1");
  ASSERT_EQ(ra.status, 0) << ra.err;
  ASSERT_EQ(rb.status, 0) << rb.err;
  ASSERT_EQ(rc.status, 0) << rc.err;
  const std::string pa = readFile(a, "path"), pb = readFile(b, "path"), pc = readFile(c, "path");
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(pa, pc);  // the planners do not depend on the thread count
  EXPECT_NE(ra.out.find("Easy: lazyprm with the voxel sampler, seed 11, 2 thread(s)\nsolved in "),
            std::string::npos)
      << ra.out;
  EXPECT_NE(ra.out.find(", written to " + a.string() + "\n"), std::string::npos) << ra.out;
}

using testing::enclosedGoalCfg;

TEST(PlanCli, NoSolutionExitsOneAndWritesNoPath) {
  const auto cfg = enclosedGoalCfg();
  const auto out = scratch() / "none.path";
  // Long enough to grow a roadmap (scaled on slow builds), short enough to keep the test quick.
  const std::string limit = testing::scaledSeconds(0.5);
  const PlanRun r = plan(quoted(cfg) + " --time-limit " + limit + " --json --out " + quoted(out));
  ASSERT_EQ(r.status, 1) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solved"], false);
  EXPECT_EQ(j["path_states"], 0);
  EXPECT_DOUBLE_EQ(j["time_limit_s"].get<double>(), std::stod(limit));
  EXPECT_GT(j["roadmap_vertices"].get<int>(), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

// The second planner through the CLI: RRT-Connect with voxel-guided targets solves Easy with a
// path valid under plain FCL at 10x finer resolution, the same for 1 and 2 threads, and on the
// enclosed goal it times out with exit 1 and no path file.
TEST(PlanCli, RrtConnectSolvesEasyAndExitsOneWithoutASolution) {
  const auto a = scratch() / "rrt_a.path", b = scratch() / "rrt_b.path";
  const std::string common = kEasy + " --planner rrtconnect --seed 2 --time-limit 60 --out ";
  const PlanRun ra = plan(common + quoted(a) + " --threads 1 --json");
  ASSERT_EQ(ra.status, 0) << ra.err << ra.out;
  const auto j = nlohmann::json::parse(ra.out);
  EXPECT_EQ(j["planner"], "rrtconnect");
  EXPECT_EQ(j["solved"], true);
  ASSERT_EQ(plan(common + quoted(b) + " --threads 2").status, 0);
  EXPECT_EQ(readFile(a, "path"), readFile(b, "path"));
  const Problem pb = loadProblem(kData / "Easy.cfg");
  const std::vector<Pose> path = readPath(a);
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front().p, pb.start.p);
  EXPECT_EQ(path.back().p, pb.goal.p);
  const MeshChecker checker(pb.robot, pb.world, Se3Space(pb.bounds));
  for (std::size_t i = 1; i < path.size(); ++i)
    EXPECT_TRUE(checker.checkMotion(path[i - 1], path[i], 0.1)) << "motion " << i;

  const auto none = scratch() / "rrt_none.path";
  const PlanRun rn = plan(quoted(enclosedGoalCfg()) + " --planner rrtconnect --time-limit " +
                          testing::scaledSeconds(0.5) + " --json --out " + quoted(none));
  ASSERT_EQ(rn.status, 1) << rn.err << rn.out;
  EXPECT_EQ(nlohmann::json::parse(rn.out)["status"], "timeout");
  EXPECT_FALSE(std::filesystem::exists(none));
}

// A time limit past the clock's range is no limit: the run solves instead of timing out at once
// (Deadline once overflowed into the past). No duration is asserted.
TEST(PlanCli, ATimeLimitTooLargeForTheClockIsNoLimit) {
  for (const char* limit : {"1e308", "inf"}) {
    const PlanRun r = plan(kEasy + " --seed 1 --json --time-limit " + limit);
    ASSERT_EQ(r.status, 0) << limit << " " << r.err << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["solved"], true) << limit;
    EXPECT_EQ(j["status"], "solved") << limit;
  }
}

// Seeds are 64 bits end to end: 2^64 - 1 is accepted and reported as given, the same seed gives
// the same path, and a seed with the same low 32 bits gives another one.
TEST(PlanCli, SeedsTakeAll64Bits) {
  const auto a = scratch() / "seed_a.path", b = scratch() / "seed_b.path",
             c = scratch() / "seed_c.path";
  const std::string top = " --seed 18446744073709551615 --time-limit 60 --out ";
  const PlanRun ra = plan(kEasy + top + quoted(a) + " --json");
  ASSERT_EQ(ra.status, 0) << ra.err;
  EXPECT_EQ(nlohmann::json::parse(ra.out)["seed"].get<std::uint64_t>(), 18446744073709551615u);
  ASSERT_EQ(plan(kEasy + top + quoted(b)).status, 0);
  ASSERT_EQ(plan(kEasy + " --seed 4294967295 --time-limit 60 --out " + quoted(c)).status, 0);
  EXPECT_EQ(readFile(a, "path"), readFile(b, "path"));
  EXPECT_NE(readFile(a, "path"), readFile(c, "path"));
}

TEST(PlanCli, BadOptionsExitTwoWithTheExactMessage) {
  struct Case {
    std::string args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {kEasy + " --time-limit 0", "--time-limit: must be a positive number of seconds, got 0"},
      {kEasy + " --time-limit -2.5",
       "--time-limit: must be a positive number of seconds, got -2.5"},
      // The range and its reason as core/checks.h words them (their own test: checks_test).
      {kEasy + " --threads 0", testing::messageOf([] { requireThreadCount("--threads", 0); })},
      {kEasy + " --relaxation 27", "--relaxation: must be in 0..26, got 27"},
      {kEasy + " --resolution 1", "--resolution: must be in 2..2048, got 1"},
      {kEasy + " --rotation-weight -1", "--rotation-weight: must be a finite number >= 0, got -1"},
      {kEasy + " --rotation-weight inf",
       "--rotation-weight: must be a finite number >= 0, got inf"},
      {kEasy + " --planner rrt",
       "unknown planner 'rrt' (valid: prm, lazyprm, prmstar, rrtconnect, portfolio)"},
      {kEasy + " --sampler magic", "unknown sampler 'magic' (valid: " + samplerList() + ")"},
      {kEasy + " --sampler magic:band=2", "unknown sampler 'magic' (valid: " + samplerList() + ")"},
      {kEasy + " --sampler uniform:band=2",
       "sampler 'uniform' takes no settings (got 'uniform:band=2')"},
  };
  for (const auto& c : cases) {
    const PlanRun r = plan(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(r.err, "voxprm: error: " + c.message + "\n") << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

TEST(PlanCli, InvalidStartOrGoalSaysWhichAndWhy) {
  // Start (or goal) on the wall of the closed cube: the robot straddles its surface.
  const auto cfg = enclosedGoalCfg();
  std::string text = readFile(cfg, "cfg");
  for (const char* which : {"start", "goal"}) {
    std::string t = text;
    for (const auto& [axis, value] :
         {std::pair{"x", "4"}, std::pair{"y", "5"}, std::pair{"z", "5"}}) {
      const std::string key = std::string(which) + "." + axis + " = ";
      const auto at = t.find(key) + key.size();
      t.replace(at, t.find('\n', at) - at, value);
    }
    const auto bad = scratch() / (std::string(which) + "_bad.cfg");
    writeFileAtomic(bad, t);
    const PlanRun r = plan(quoted(bad) + " --time-limit 5");
    EXPECT_EQ(r.status, 2) << which;
    EXPECT_EQ(r.err, "voxprm: error: " + bad.string() + ": " + which +
                         " pose (x, y, z = 4, 5, 5) is in contact with the world mesh '" +
                         (scratch() / "world.obj").string() + "'\n");
  }
}

}  // namespace
}  // namespace voxprm

namespace voxprm {
namespace {

TEST(PlanCli, WritesTheRunAsViewerGlbAndPly) {
  const auto html = scratch() / "run.html", glb = scratch() / "run.glb",
             ply = scratch() / "run.ply";
  const auto slices = scratch() / "slices";
  const PlanRun r = plan(kEasy + " --seed 2 --quiet --html " + quoted(html) + " --glb " +
                         quoted(glb) + " --ply " + quoted(ply) + " --slices " + quoted(slices));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string g = readFile(glb, "glb"), p = readFile(ply, "ply"), h = readFile(html, "html");
  EXPECT_EQ(g.substr(0, 4), "glTF");
  EXPECT_EQ(p.substr(0, 4), "ply\n");
  EXPECT_NE(h.find("roadmap edges"), std::string::npos);
  EXPECT_NE(h.find("roadmap vertices"), std::string::npos);
  for (const char* axis : {"x", "y", "z"}) {
    const std::string png =
        readFile(slices / (std::string("Easy_roadmap_") + axis + ".png"), "png");
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
}

}  // namespace
}  // namespace voxprm
