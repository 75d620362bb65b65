// The contract every planner keeps (as OMPL's tests/base/PlannerTest.h, one parameterized test
// for all): solve, solve again, clear and solve again, stop at once when the time is up; the
// returned path starts and ends at the query and passes the 10x finer motion check; the same
// seed gives the same path.
#include <gtest/gtest.h>

#include "../support/fake_checker.h"
#include "../support/input_error.h"
#include "planner_helpers.h"
#include "synthetic_problems.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/planning/path_tools.h"
#include "voxprm/planning/planner.h"
#include "voxprm/sampling/uniform_sampler.h"

namespace voxprm {
namespace {

using testing::SyntheticProblem;

constexpr double kGenerous = 60.0;  // s; the problems solve in well under a second

std::unique_ptr<Planner> plannerFor(const std::string& name, const SyntheticProblem& p,
                                    PlannerConfig config = {}) {
  return makePlanner(name, testing::uniformContext(p), config);
}

// The tree planners (RRT-Connect) draw one target an iteration, not batches of samples.
bool isTree(const std::string& name) { return name == "rrtconnect"; }
// The portfolio's counts are its two members' together (portfolio_test.cpp has its own).
bool isPortfolio(const std::string& name) { return name == "portfolio"; }

// `checked`: the call checked something (a tree planner's or the portfolio's second call returns
// the solution it holds without a check).
void expectValidSolution(const PlanResult& r, const SyntheticProblem& p, bool checked = true) {
  ASSERT_EQ(r.status, PlanStatus::kSolved) << toString(r.status);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front().p, p.start.p);
  EXPECT_EQ(r.path.back().p, p.goal.p);
  EXPECT_TRUE(p.checker->isValid(r.path.front()));
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i)
    EXPECT_TRUE(p.checker->checkMotion(r.path[i], r.path[i + 1], 0.1)) << "segment " << i;
  EXPECT_EQ(r.stats.path_states, r.path.size());
  EXPECT_DOUBLE_EQ(r.stats.path_length, pathLength(p.checker->space(), r.path));
  EXPECT_GE(r.stats.roadmap_vertices, 2u);
  if (checked) {
    EXPECT_GT(r.stats.checks.state_checks, 0u);
  }
}

using testing::samePath;

class PlannerContract : public ::testing::TestWithParam<std::string> {};

TEST_P(PlannerContract, SolveSolveAgainClearSolve) {
  const auto p = testing::wallWithHole();
  auto planner = plannerFor(GetParam(), p);
  EXPECT_EQ(planner->name(), GetParam());
  const PlanResult first = planner->solve(Deadline(kGenerous));
  expectValidSolution(first, p);
  EXPECT_GE(first.stats.samples_drawn, 1u);  // the wall blocks the straight line
  if (isPortfolio(GetParam())) {
    EXPECT_LE(first.stats.sampler.calls, first.stats.samples_drawn);
  } else if (isTree(GetParam())) {
    // Targets: the sampler's valid poses and unchecked uniform ones, one an iteration.
    EXPECT_LE(first.stats.sampler.calls, first.stats.samples_drawn);
    EXPECT_EQ(first.stats.samples_drawn / PlannerConfig{}.batch_size, first.stats.batches);
    EXPECT_EQ(first.stats.roadmap_edges + 2, first.stats.roadmap_vertices);  // two trees
  } else {
    EXPECT_GE(first.stats.batches, 1u);
    EXPECT_EQ(first.stats.samples_drawn, first.stats.batches * PlannerConfig{}.batch_size);
    EXPECT_EQ(first.stats.sampler.calls, first.stats.samples_drawn);
  }
  EXPECT_EQ(first.stats.sampler.calls - first.stats.sampler.successes, first.stats.samples_failed);
  EXPECT_GE(first.stats.sampler.attempts, first.stats.sampler.calls);

  const PlanResult again = planner->solve(Deadline(kGenerous));  // continues the roadmap
  expectValidSolution(again, p, !isTree(GetParam()) && !isPortfolio(GetParam()));
  EXPECT_EQ(again.stats.batches, 0u);
  EXPECT_GE(again.stats.roadmap_vertices, first.stats.roadmap_vertices);

  planner->clear();
  const PlanResult third = planner->solve(Deadline(kGenerous));
  expectValidSolution(third, p);
  EXPECT_TRUE(samePath(first.path, third.path));
  EXPECT_EQ(first.stats.roadmap_vertices, third.stats.roadmap_vertices);
  EXPECT_EQ(first.stats.roadmap_edges, third.stats.roadmap_edges);
}

TEST_P(PlannerContract, StopsAtOnceWhenTheTimeIsUp) {
  const auto p = testing::wallWithHole();
  auto planner = plannerFor(GetParam(), p);
  const PlanResult r = planner->solve(Deadline(0.0));
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.stats.batches, 0u);
  EXPECT_EQ(r.stats.samples_drawn, 0u);
  EXPECT_EQ(r.stats.checks.motion_checks, 0u);
  // Still usable afterwards.
  expectValidSolution(planner->solve(Deadline(kGenerous)), p);
}

// The planner knows its checker only through the CollisionChecker interface: on a fake ball
// checker among boxes (no meshes at all) it plans as well, and every state of the returned
// path, at 10x the motion resolution, is free by the fake's closed-form test.
TEST_P(PlannerContract, PlansOnAnyChecker) {
  const Se3Space space(testing::cube(0, 10), Se3Weights{}, 0.01);
  const testing::FakeBallChecker fake(
      0.5, {Aabb{Vec3(4.8, 0, 0), Vec3(5.2, 10, 4)}, Aabb{Vec3(4.8, 0, 6), Vec3(5.2, 10, 10)}},
      space);
  const Pose start = testing::at(2, 5, 1), goal = testing::at(8, 5, 1);
  ASSERT_FALSE(fake.checkMotion(start, goal));  // the wall is in the way
  const CollisionChecker* checker = &fake;
  PlanningContext ctx{checker, start, goal,
                      [checker] { return std::make_unique<UniformSampler>(*checker); }};
  const PlanResult r = makePlanner(GetParam(), std::move(ctx))->solve(Deadline(kGenerous));
  ASSERT_TRUE(r.solved());
  EXPECT_EQ(r.path.front().p, start.p);
  EXPECT_EQ(r.path.back().p, goal.p);
  int states = 0;
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
    const unsigned n = segmentCount(space, r.path[i], r.path[i + 1], 0.1);
    for (unsigned k = 0; k <= n; ++k, ++states)
      ASSERT_TRUE(
          fake.validByHand(space.interpolate(r.path[i], r.path[i + 1], static_cast<double>(k) / n)))
          << "segment " << i << " state " << k;
  }
  EXPECT_GT(states, 50);
}

TEST_P(PlannerContract, SolvesTheBoxWithASlot) {
  const auto p = testing::boxWithSlot();
  auto planner = plannerFor(GetParam(), p);
  const PlanResult r = planner->solve(Deadline(kGenerous));
  expectValidSolution(r, p);
}

TEST_P(PlannerContract, SameSeedSamePathForEachThreadCount) {
  const auto p = testing::boxWithSlot();
  std::vector<std::vector<Pose>> paths;
  for (unsigned threads : {1u, 2u, 1u, 2u, 3u}) {
    PlannerConfig config;
    config.threads = threads;
    config.seed = 7;
    auto planner = plannerFor(GetParam(), p, config);
    const PlanResult r = planner->solve(Deadline(kGenerous));
    expectValidSolution(r, p);
    paths.push_back(r.path);
  }
  // Same seed and thread count: same path; and the planners do not depend on the thread count.
  EXPECT_TRUE(samePath(paths[0], paths[2]));
  EXPECT_TRUE(samePath(paths[1], paths[3]));
  EXPECT_TRUE(samePath(paths[0], paths[1]));
  EXPECT_TRUE(samePath(paths[0], paths[4]));

  PlannerConfig other;
  other.seed = 8;
  const PlanResult r8 = plannerFor(GetParam(), p, other)->solve(Deadline(kGenerous));
  expectValidSolution(r8, p);
  EXPECT_FALSE(samePath(paths[0], r8.path));
}

TEST_P(PlannerContract, ReportsWhichEndIsInvalidAndWhy) {
  struct Case {
    Pose start, goal;
    PlanStatus status;
    const char* message;
  };
  const std::vector<Case> cases = {
      {testing::at(-1, 2, 2), testing::at(8, 2, 2), PlanStatus::kInvalidStart,
       "start pose is invalid: out of bounds"},
      {testing::at(5, 1, 1), testing::at(8, 2, 2), PlanStatus::kInvalidStart,
       "start pose is invalid: in contact with the world"},
      {testing::at(2, 2, 2), testing::at(8, 2, 10.5), PlanStatus::kInvalidGoal,
       "goal pose is invalid: out of bounds"},
      {testing::at(2, 2, 2), testing::at(5.3, 8, 8), PlanStatus::kInvalidGoal,
       "goal pose is invalid: in contact with the world"},
  };
  for (const auto& c : cases) {
    auto p = testing::wallWithHole();
    p.start = c.start;
    p.goal = c.goal;
    const PlanResult r = plannerFor(GetParam(), p)->solve(Deadline(kGenerous));
    EXPECT_EQ(r.status, c.status);
    EXPECT_EQ(r.message, c.message);
    EXPECT_TRUE(r.path.empty());
  }
}

TEST_P(PlannerContract, NeverReturnsAPathThatFailsTheFineCheck) {
  // A closed wall: no solution exists, but at the coarse resolution (0.2 of the extent) edges
  // tunnel through it; the 10x finer re-validation must reject every such candidate.
  const auto p = testing::wallWithHole(0.0, 0.5, 0.1, 0.2);
  ASSERT_TRUE(p.checker->checkMotion(testing::at(4, 2, 2), testing::at(6, 2, 2)));
  auto planner = plannerFor(GetParam(), p);
  const PlanResult r = planner->solve(Deadline(1.0));
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_TRUE(r.path.empty());
  EXPECT_GT(r.stats.rejected_paths, 0u);
}

// simplify_rounds: the same roadmap and shortcut path (the simplification runs after them), then
// a path no longer than it, valid at the fine resolution, its time counted in simplify_s; the
// same seed gives the same simplified path.
TEST_P(PlannerContract, SimplifiesTheShortcutPathWithoutLengtheningIt) {
  const auto p = testing::boxWithSlot();
  const PlannerConfig plain;
  PlannerConfig simplified = plain;
  simplified.simplify_rounds = 3;
  const PlanResult a = plannerFor(GetParam(), p, plain)->solve(Deadline(kGenerous));
  const PlanResult b = plannerFor(GetParam(), p, simplified)->solve(Deadline(kGenerous));
  const PlanResult c = plannerFor(GetParam(), p, simplified)->solve(Deadline(kGenerous));
  expectValidSolution(a, p);
  expectValidSolution(b, p);
  EXPECT_EQ(a.stats.roadmap_vertices, b.stats.roadmap_vertices);
  EXPECT_LE(b.stats.path_length, a.stats.path_length + 1e-12);
  EXPECT_EQ(a.stats.simplify_s, 0.0);
  EXPECT_GT(b.stats.simplify_s, 0.0);
  EXPECT_LE(b.stats.simplify_s, b.stats.query_s);
  EXPECT_TRUE(samePath(b.path, c.path));
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerContract,
                         ::testing::Values("prm", "lazyprm", "prmstar", "rrtconnect", "portfolio"),
                         [](const auto& info) { return info.param; });

TEST(LazyPrm, ChecksOnlyTheEdgesOfCandidatePaths) {
  // PRM checks every one of its k = 10 candidate edges per vertex; LazyPRM only those on
  // candidate paths, so on the same problem it makes far fewer motion checks per roadmap edge.
  const auto p = testing::boxWithSlot();
  const PlanResult prm = plannerFor("prm", p)->solve(Deadline(kGenerous));
  const PlanResult lazy = plannerFor("lazyprm", p)->solve(Deadline(kGenerous));
  expectValidSolution(prm, p);
  expectValidSolution(lazy, p);
  // PRM: at least one check per edge kept (rejected candidates add more).
  EXPECT_GE(prm.stats.checks.motion_checks, prm.stats.roadmap_edges);
  EXPECT_LT(lazy.stats.checks.motion_checks * 4, lazy.stats.roadmap_edges);
  EXPECT_GE(lazy.stats.queries, 1u);
}

TEST(PlannerFactory, NamesAndErrors) {
  EXPECT_EQ(plannerNames(),
            (std::vector<std::string>{"prm", "lazyprm", "prmstar", "rrtconnect", "portfolio"}));
  EXPECT_EQ(roadmapPlannerNames(), (std::vector<std::string>{"prm", "lazyprm", "prmstar"}));
  const auto p = testing::wallWithHole();
  try {
    (void)plannerFor("rrt", p);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "unknown planner 'rrt' (valid: prm, lazyprm, prmstar, rrtconnect, portfolio)");
  }
  // Threads: 1..maxThreads(), in the words of core/checks.h (checks_test has them).
  for (const auto threads : {0u, static_cast<unsigned>(maxThreads() + 1)}) {
    PlannerConfig config;
    config.threads = threads;
    EXPECT_EQ(testing::messageOf([&] { (void)plannerFor("prm", p, config); }),
              testing::messageOf([&] { requireThreadCount("planner threads", threads); }));
  }
  PlannerConfig negative;
  negative.neighbor_rotation_weight = -0.5;
  try {
    (void)plannerFor("prm", p, negative);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "planner neighbour rotation weight: must be a finite number >= 0, got -0.5");
  }
  PlannerConfig no_batch;
  no_batch.batch_size = 0;
  EXPECT_EQ(testing::messageOf([&] { (void)plannerFor("prm", p, no_batch); }),
            "planner batch size: must be at least 1, got 0");
  PlannerConfig coarse;
  coarse.revalidate_scale = 1.5;
  EXPECT_EQ(testing::messageOf([&] { (void)plannerFor("prm", p, coarse); }),
            "planner re-validation scale: must be in (0, 1], got 1.5");
}

}  // namespace
}  // namespace voxprm
