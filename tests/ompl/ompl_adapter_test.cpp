// The OMPL plug-in: voxprm's voxel sampler inside OMPL 1.5 (ValidStateSampler + allocator).
#include "voxprm/ompl/ompl_adapter.h"
#include "voxprm/collision/mesh_checker.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include <ompl/base/ScopedState.h>

#include "voxprm/core/error.h"
#include "voxprm/sampling/voxel_sampler.h"

namespace voxprm {
namespace {

namespace ob = ::ompl::base;

// A 0.4 m thick wall across x = 5 of the [0, 10]^3 space with a square hole of side 2 around
// (y, z) = (5, 5); a cube robot of side 1; start and goal on either side.
struct NarrowPassage {
  TriangleMesh robot = makeBox(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  TriangleMesh world;
  Aabb bounds{Vec3::Zero(), Vec3::Constant(10)};
  Pose start{Vec3(2, 2, 2), Quat::Identity()};
  Pose goal{Vec3(8, 8, 8), Quat::Identity()};
  NarrowPassage() {
    const double x0 = 4.8, x1 = 5.2, h0 = 4.0, h1 = 6.0;
    world.append(makeBox({x0, 0, 0}, {x1, h0, 10}));
    world.append(makeBox({x0, h1, 0}, {x1, 10, 10}));
    world.append(makeBox({x0, h0, 0}, {x1, h1, h0}));
    world.append(makeBox({x0, h0, h1}, {x1, h1, 10}));
  }
};

TEST(OmplAdapter, PoseConversionRoundTrips) {
  auto space = makeOmplSe3Space(Aabb{Vec3::Zero(), Vec3::Constant(1)});
  ob::ScopedState<ob::SE3StateSpace> s(space);
  const Pose x{Vec3(0.1, 0.2, 0.3), Quat(0.5, -0.5, 0.5, 0.5)};
  poseToOmpl(x, s.get());
  const Pose y = poseFromOmpl(s.get());
  EXPECT_EQ(x.p, y.p);
  EXPECT_EQ(x.q.coeffs(), y.q.coeffs());
}

TEST(OmplAdapter, VoxelSamplerGivesValidStatesThroughOmplsChecker) {
  NarrowPassage w;
  const Se3Space space(w.bounds);
  const MeshChecker checker(w.robot, w.world, space);
  auto ospace = makeOmplSe3Space(w.bounds);
  auto si = std::make_shared<ob::SpaceInformation>(ospace);
  si->setStateValidityChecker([&](const ob::State* s) { return checker.isValid(poseFromOmpl(s)); });
  si->setup();
  VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
  cfg.cells_longest_axis = 64;
  const auto guide = VoxelGuide::build(w.world, w.robot, w.bounds, cfg);
  const auto alloc = omplVoxelSamplerAllocator(guide, 5);
  auto a = alloc(si.get()), b = omplVoxelSamplerAllocator(guide, 5)(si.get());
  ob::ScopedState<ob::SE3StateSpace> sa(ospace), sb(ospace);
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(a->sample(sa.get()));
    ASSERT_TRUE(b->sample(sb.get()));
    ASSERT_TRUE(checker.isValid(poseFromOmpl(sa.get())));
    // Same seed, same allocation order: the same states.
    ASSERT_EQ(poseFromOmpl(sa.get()).p, poseFromOmpl(sb.get()).p);
  }
  // Gaussian pairs alone: the state handed back is the pair's valid pose, not the last one
  // checked (the adapter once returned the second pose of a pair whose first was the valid one).
  cfg.uniform_fraction = 0.0;
  cfg.gaussian_fraction = 1.0;
  const auto pairs =
      omplVoxelSamplerAllocator(VoxelGuide::build(w.world, w.robot, w.bounds, cfg), 7);
  auto g = pairs(si.get());
  for (int i = 0; i < 200; ++i) {
    ASSERT_TRUE(g->sample(sa.get()));
    ASSERT_TRUE(checker.isValid(poseFromOmpl(sa.get()))) << i;
  }
}

TEST(OmplAdapter, OmplsPrmWithTheVoxelSamplerSolvesANarrowPassage) {
  NarrowPassage w;
  const Se3Space space(w.bounds);
  const MeshChecker checker(w.robot, w.world, space);
  VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
  cfg.cells_longest_axis = 64;
  cfg.free_seeds_world = {w.start.p, w.goal.p};
  const auto guide = VoxelGuide::build(w.world, w.robot, w.bounds, cfg);
  const OmplRun run = runOmplPrm(checker, w.start, w.goal, "voxel", 30.0, 7, guide);
  ASSERT_TRUE(run.solved);
  ASSERT_GE(run.path.size(), 2u);
  EXPECT_EQ(run.path.front().p, w.start.p);
  EXPECT_EQ(run.path.back().p, w.goal.p);
  // OMPL's path is re-checked with voxprm's checker at OMPL's resolution; it has to go through
  // the hole (x crosses 5 only where |y - 5|, |z - 5| < 1).
  bool crossed = false;
  for (std::size_t i = 0; i < run.path.size(); ++i) {
    ASSERT_TRUE(checker.isValid(run.path[i]));
    if (i > 0) {
      ASSERT_TRUE(checker.checkMotion(run.path[i - 1], run.path[i]));
    }
    crossed |= run.path[i].p.x() > 5;
  }
  EXPECT_TRUE(crossed);
  EXPECT_GT(run.roadmap_vertices, 2u);
}

// OMPL's own clock arithmetic overflows on a huge limit (an instant timeout): such a limit is no
// limit, as a Deadline's. No duration is asserted.
TEST(OmplAdapter, ATimeLimitTooLargeForTheClockIsNoLimit) {
  NarrowPassage w;
  const Se3Space space(w.bounds);
  const MeshChecker checker(w.robot, w.world, space);
  VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
  cfg.cells_longest_axis = 64;
  cfg.free_seeds_world = {w.start.p, w.goal.p};
  const auto guide = VoxelGuide::build(w.world, w.robot, w.bounds, cfg);
  for (const double limit : {1e308, std::numeric_limits<double>::infinity()})
    EXPECT_TRUE(runOmplPrm(checker, w.start, w.goal, "voxel", limit, 7, guide).solved) << limit;
}

TEST(OmplAdapter, UnknownOmplSamplerListsTheValidOnes) {
  NarrowPassage w;
  const MeshChecker checker(w.robot, w.world, Se3Space(w.bounds));
  try {
    (void)runOmplPrm(checker, w.start, w.goal, "magic", 1.0, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "unknown OMPL sampler 'magic' (valid: uniform, gaussian, obstacle, bridge, "
                 "maxclear, voxel)");
  }
}

// OMPL's other planners through the same harness: RRT-Connect and KPIECE solve the passage, and
// the simplified path (simplifyMax) keeps the start and goal and is no longer than the raw one.
TEST(OmplAdapter, OmplsPlannersSolveTheNarrowPassageAndSimplify) {
  NarrowPassage w;
  const MeshChecker checker(w.robot, w.world, Se3Space(w.bounds));
  for (const char* planner : {"rrtconnect", "kpiece"}) {
    const OmplRun run = runOmplPlanner(checker, w.start, w.goal, planner, "", 30.0, 7, nullptr,
                                       /*simplify=*/true);
    ASSERT_TRUE(run.solved) << planner;
    EXPECT_GT(run.roadmap_vertices, 2u) << planner;
    EXPECT_EQ(run.collision_checks, run.checks.state_checks);
    ASSERT_TRUE(run.simplified) << planner;
    ASSERT_GE(run.simplified_path.size(), 2u) << planner;
    EXPECT_EQ(run.simplified_path.front().p, w.start.p) << planner;
    EXPECT_EQ(run.simplified_path.back().p, w.goal.p) << planner;
    EXPECT_LE(run.simplified_length, run.path_length + 1e-9) << planner;
    EXPECT_GT(run.simplify_checks.state_checks, 0u) << planner;
    for (std::size_t i = 1; i < run.path.size(); ++i)
      ASSERT_TRUE(checker.checkMotion(run.path[i - 1], run.path[i])) << planner;
  }
}

// The optimizing planners return their first path: with no time limit at all, RRT* and BIT*
// would otherwise never return (a hang fails the test by ctest's timeout).
TEST(OmplAdapter, OptimizingPlannersReturnTheirFirstPath) {
  NarrowPassage w;
  const MeshChecker checker(w.robot, w.world, Se3Space(w.bounds));
  for (const char* planner : {"rrtstar", "bitstar"}) {
    EXPECT_TRUE(omplPlannerOptimizes(planner));
    EXPECT_TRUE(runOmplPlanner(checker, w.start, w.goal, planner, "",
                               std::numeric_limits<double>::infinity(), 7)
                    .solved)
        << planner;
  }
  EXPECT_FALSE(omplPlannerOptimizes("rrtconnect"));
}

TEST(OmplAdapter, UnknownPlannerOrASamplerForAPlannerThatTakesNoneIsRefused) {
  NarrowPassage w;
  const MeshChecker checker(w.robot, w.world, Se3Space(w.bounds));
  try {
    (void)runOmplPlanner(checker, w.start, w.goal, "magic", "", 1.0, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("unknown OMPL planner 'magic' (valid: rrt, rrtconnect, ", 0),
        0u)
        << e.what();
  }
  EXPECT_THROW((void)runOmplPlanner(checker, w.start, w.goal, "rrtconnect", "gaussian", 1.0, 1),
               InputError);
}

}  // namespace
}  // namespace voxprm
