// The portfolio planner beyond the planner contract (planner_contract_test.cpp runs that on it
// too): its path is the path its winning member finds when it plans alone with the same
// settings (the members do not disturb each other), the turns keep the members' work balanced,
// and the result is the same for any thread count.
#include "voxprm/planning/portfolio.h"

#include <gtest/gtest.h>

#include <set>

#include "planner_helpers.h"
#include "synthetic_problems.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/collision/path_check.h"
#include "voxprm/problem/planning_setup.h"

namespace voxprm {
namespace {

constexpr double kGenerous = 60.0;  // s; each problem here solves in well under a second

using testing::samePath;

void expectBalanced(const Portfolio& planner) {
  for (int m = 0; m < 2; ++m)
    EXPECT_LE(planner.workOf(m) - planner.lastTurnWork(m), planner.workOf(1 - m))
        << "member " << m << " had a turn while it was ahead";
}

TEST(Portfolio, ThePathIsTheWinnersAsItPlansAlone) {
  const auto p = testing::boxWithSlot();
  std::set<int> winners;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    PlannerConfig config;
    config.seed = seed;
    Portfolio planner(testing::uniformContext(p), config);
    const PlanResult r = planner.solve(Deadline(kGenerous));
    ASSERT_TRUE(r.solved()) << "seed " << seed;
    ASSERT_TRUE(planner.solvedBy().has_value());
    const int m = *planner.solvedBy();
    winners.insert(m);
    expectBalanced(planner);
    PlanResult alone;
    if (m == 0) {
      Prm prm(PrmVariant::kPrm, testing::uniformContext(p), config);
      alone = prm.solve(Deadline(kGenerous));
      EXPECT_EQ(alone.stats.roadmap_vertices, planner.prm().roadmap().vertexCount());
    } else {
      RrtConnect rrt(testing::uniformContext(p), Portfolio::rrtConfig(config));
      alone = rrt.solve(Deadline(kGenerous));
      EXPECT_EQ(alone.stats.roadmap_vertices, planner.rrtConnect().tree(0).poses.size() +
                                                  planner.rrtConnect().tree(1).poses.size());
    }
    ASSERT_TRUE(alone.solved()) << "seed " << seed;
    EXPECT_TRUE(samePath(r.path, alone.path)) << "seed " << seed << ", member " << m;
    EXPECT_DOUBLE_EQ(r.stats.path_length, alone.stats.path_length);
    // Both members' vertices are counted.
    EXPECT_EQ(r.stats.roadmap_vertices, planner.prm().roadmap().vertexCount() +
                                            planner.rrtConnect().tree(0).poses.size() +
                                            planner.rrtConnect().tree(1).poses.size());
    // A second call returns the same path at no cost.
    const PlanResult again = planner.solve(Deadline(kGenerous));
    ASSERT_TRUE(again.solved());
    EXPECT_TRUE(samePath(r.path, again.path));
    EXPECT_EQ(again.stats.checks.state_checks, 0u);
  }
  // Over these seeds each member finds the path at least once, so both branches ran.
  EXPECT_EQ(winners, (std::set<int>{0, 1}));
}

TEST(Portfolio, NoSolutionIsATimeoutWithBothMembersWorkingInBalance) {
  const auto p = testing::wallWithHole(0.0);  // closed: no path at any resolution
  Portfolio planner(testing::uniformContext(p), PlannerConfig{});
  // Short calls, each going on where the last stopped, until both members have had turns: the
  // count of calls, not their time, bounds the test (sanitizer builds run far slower).
  int calls = 0;
  double vertices = 0;
  while (calls < 400 && (planner.workOf(0) == 0.0 || planner.workOf(1) == 0.0 || calls < 3)) {
    const PlanResult r = planner.solve(Deadline(0.05));
    ++calls;
    EXPECT_EQ(r.status, PlanStatus::kTimeout);
    EXPECT_TRUE(r.path.empty());
    EXPECT_GE(static_cast<double>(r.stats.roadmap_vertices), vertices);
    vertices = static_cast<double>(r.stats.roadmap_vertices);
    expectBalanced(planner);
  }
  EXPECT_GT(planner.workOf(0), 0.0);
  EXPECT_GT(planner.workOf(1), 0.0);
}

TEST(Portfolio, SolvesEasyWithTheVoxelSamplerTheSameForAnyThreadCount) {
  const Problem pb = loadProblem(VOXPRM_DATA_DIR "/omplapp/Easy.cfg");
  const MeshChecker plain(pb.robot, pb.world, Se3Space(pb.bounds));
  std::vector<std::vector<Pose>> paths;
  std::vector<double> work;
  for (const unsigned threads : {1u, 2u}) {
    PlanningSetup setup(pb, {.sampler = "voxel", .threads = threads});
    PlannerConfig config;
    config.seed = 7;
    config.threads = threads;
    Portfolio planner(setup.planningContext(), config);
    const PlanResult r = planner.solve(Deadline(kGenerous));
    ASSERT_TRUE(r.solved()) << toString(r.status);
    EXPECT_EQ(r.path.front().p, pb.start.p);
    EXPECT_EQ(r.path.back().p, pb.goal.p);
    EXPECT_TRUE(isPathValid(plain, r.path, 0.1));  // FCL alone at 10x finer
    paths.push_back(r.path);
    work.push_back(planner.workOf(0) + planner.workOf(1));
  }
  EXPECT_TRUE(samePath(paths[0], paths[1]));
  EXPECT_EQ(work[0], work[1]);
}

}  // namespace
}  // namespace voxprm
