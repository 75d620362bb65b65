// RRT-Connect beyond the planner contract (planner_contract_test.cpp runs that on it too): the
// trees hold only checked motions, it solves OMPL.app's Easy with the voxel sampler and the
// certificate, the same for any thread count, with paths valid under plain FCL at 10x finer
// resolution, and a problem without a solution ends in a timeout with the trees grown.
#include "voxprm/planning/rrt_connect.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "planner_helpers.h"
#include "synthetic_problems.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/collision/path_check.h"
#include "voxprm/problem/planning_setup.h"

namespace voxprm {
namespace {

constexpr double kGenerous = 60.0;  // s; each problem here solves in well under a second

using testing::samePath;

TEST(RrtConnect, EveryTreeEdgeIsAValidMotionFromItsParent) {
  const auto p = testing::boxWithSlot();
  PlannerConfig config;
  config.seed = 3;
  RrtConnect planner(testing::uniformContext(p), config);
  const PlanResult r = planner.solve(Deadline(kGenerous));
  ASSERT_TRUE(r.solved());
  for (int t = 0; t < 2; ++t) {
    const RrtConnect::Tree& tree = planner.tree(t);
    ASSERT_GE(tree.poses.size(), 1u);
    EXPECT_EQ(tree.poses[0].p, (t == 0 ? p.start : p.goal).p);  // the roots
    for (std::size_t v = 1; v < tree.poses.size(); ++v) {
      ASSERT_LT(tree.parent[v], v);
      EXPECT_TRUE(p.checker->isValid(tree.poses[v])) << "tree " << t << " vertex " << v;
      EXPECT_TRUE(p.checker->checkMotion(tree.poses[tree.parent[v]], tree.poses[v]))
          << "tree " << t << " vertex " << v;
    }
  }
  EXPECT_EQ(r.stats.roadmap_vertices, planner.tree(0).poses.size() + planner.tree(1).poses.size());
  // A second call returns the solution the trees hold, at no cost.
  const PlanResult again = planner.solve(Deadline(kGenerous));
  ASSERT_TRUE(again.solved());
  EXPECT_TRUE(samePath(r.path, again.path));
  EXPECT_EQ(again.stats.samples_drawn, 0u);
  EXPECT_EQ(again.stats.checks.motion_checks, 0u);
}

TEST(RrtConnect, SolvesEasyWithTheVoxelSamplerTheSameForAnyThreadCount) {
  const Problem pb = loadProblem(VOXPRM_DATA_DIR "/omplapp/Easy.cfg");
  const MeshChecker plain(pb.robot, pb.world, Se3Space(pb.bounds));
  std::vector<std::vector<Pose>> paths;
  for (const unsigned threads : {1u, 2u}) {
    PlanningSetup setup(pb, {.sampler = "voxel", .threads = threads});
    PlannerConfig config;
    config.seed = 5;
    config.threads = threads;
    const PlanResult r =
        makePlanner("rrtconnect", setup.planningContext(), config)->solve(Deadline(kGenerous));
    ASSERT_TRUE(r.solved()) << toString(r.status);
    EXPECT_EQ(r.path.front().p, pb.start.p);
    EXPECT_EQ(r.path.back().p, pb.goal.p);
    // FCL alone at 10x finer: the certificate let no invalid motion through.
    EXPECT_TRUE(isPathValid(plain, r.path, 0.1));
    EXPECT_GT(r.stats.sampler.calls, 0u);  // voxel-guided targets were drawn
    paths.push_back(r.path);
  }
  EXPECT_TRUE(samePath(paths[0], paths[1]));
}

TEST(RrtConnect, NoSolutionIsATimeoutWithGrownTrees) {
  // A closed wall: no path at any resolution.
  const auto p = testing::wallWithHole(0.0);
  RrtConnect planner(testing::uniformContext(p), PlannerConfig{});
  const PlanResult r = planner.solve(Deadline(0.3));
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_TRUE(r.path.empty());
  EXPECT_GT(r.stats.roadmap_vertices, 2u);
  EXPECT_GT(r.stats.samples_drawn, 0u);
  EXPECT_EQ(r.stats.rejected_paths, 0u);  // no candidate at all
}

}  // namespace
}  // namespace voxprm
