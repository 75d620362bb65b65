#include "voxprm/planning/path_tools.h"

#include <gtest/gtest.h>

#include <cmath>

#include "synthetic_problems.h"
#include "voxprm/collision/certified_checker.h"
#include "voxprm/collision/clearance_certifier.h"
#include "voxprm/geometry/robot_radii.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {
namespace {

using testing::at;

TEST(PathTools, LengthIsTheSumOfDistances) {
  const Se3Space space(testing::cube(0, 10));
  const std::vector<Pose> path = {at(0, 0, 0), at(3, 4, 0), at(3, 4, 2)};
  EXPECT_DOUBLE_EQ(pathLength(space, path), 7.0);
  EXPECT_EQ(pathLength(space, {}), 0.0);
}

// The total turning of the position polyline: right angles add up, a subdivided segment and a
// pure rotation in place add nothing, a reversal is pi.
TEST(PathTools, PositionTurningSumsTheAnglesBetweenSegments) {
  EXPECT_EQ(positionTurning({}), 0.0);
  EXPECT_EQ(positionTurning({at(0, 0, 0), at(1, 0, 0)}), 0.0);
  EXPECT_NEAR(positionTurning({at(0, 0, 0), at(1, 0, 0), at(2, 0, 0), at(3, 0, 0)}), 0.0, 1e-15);
  const double right = std::acos(0.0);
  EXPECT_NEAR(positionTurning({at(0, 0, 0), at(3, 0, 0), at(3, 4, 0), at(3, 4, 2)}), 2 * right,
              1e-12);
  // A rotation in place between the two segments (the same position twice) is skipped.
  Pose turned = at(3, 0, 0);
  turned.q = Quat(std::cos(0.5), std::sin(0.5), 0, 0);
  EXPECT_NEAR(positionTurning({at(0, 0, 0), at(3, 0, 0), turned, at(3, 4, 0)}), right, 1e-12);
  EXPECT_NEAR(positionTurning({at(0, 0, 0), at(1, 1, 0), at(2, 2, 0), at(2, 2, 5)}), right, 1e-12);
  EXPECT_NEAR(positionTurning({at(0, 0, 0), at(2, 0, 0), at(1, 0, 0)}), 2 * right, 1e-12);
}

TEST(PathTools, ShortcutCollapsesAFreeZigZagAndKeepsEndpoints) {
  const auto p = testing::wallWithHole();
  std::vector<Pose> path;
  for (int i = 0; i <= 8; ++i) path.push_back(at(1 + 0.3 * i, 2 + (i % 2), 2));  // x < 4.3: free
  Rng rng(1);
  const auto out = shortcutPath(*p.checker, path, rng, 20);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.front().p, path.front().p);
  EXPECT_EQ(out.back().p, path.back().p);
}

TEST(PathTools, ShortcutNeverCutsThroughTheWall) {
  const auto p = testing::wallWithHole();
  // Through the hole: start side -> hole centre -> goal side.
  const std::vector<Pose> path = {at(2, 2, 2), at(3, 5, 5), at(5, 5, 5), at(7, 5, 5), at(8, 2, 2)};
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(seed);
    const auto out = shortcutPath(*p.checker, path, rng, 50);
    ASSERT_GE(out.size(), 3u);
    for (std::size_t i = 0; i + 1 < out.size(); ++i)
      EXPECT_TRUE(p.checker->checkMotion(out[i], out[i + 1]));
  }
}

/// `p` turned by `angle` about z.
Pose turnedAt(double x, double y, double z, double angle) {
  Pose pose = at(x, y, z);
  pose.q = Quat(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
  return pose;
}

// Through the wall's hole with detours and a wobbling rotation: for every seed the simplified
// path keeps its endpoints, passes checkMotion at the checker's resolution and at the finer
// scale on every segment, is strictly shorter, and is the same for the same seed.
TEST(PathTools, SimplifyKeepsThePathValidAndShortensItDeterministically) {
  const auto p = testing::wallWithHole();
  const std::vector<Pose> path = {turnedAt(2, 2, 2, 0.0),  turnedAt(2.5, 6, 3, 0.5),
                                  turnedAt(3, 5, 5, -0.5), turnedAt(5, 5, 5, 0.5),
                                  turnedAt(7, 5, 5, -0.5), turnedAt(7.5, 3, 7, 0.5),
                                  turnedAt(8, 2, 2, 0.0)};
  const Se3Space& space = p.checker->space();
  for (const Pose& x : path) ASSERT_TRUE(p.checker->isValid(x));
  ASSERT_TRUE(invalidSegments(*p.checker, path, 0.1, 1).empty());
  const double before = pathLength(space, path);
  const SimplifyOptions options{.rounds = 5, .segment_scale = 0.1};
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(seed), again(seed);
    const auto out = simplifyPath(*p.checker, path, rng, options);
    const auto twice = simplifyPath(*p.checker, path, again, options);
    ASSERT_EQ(out.size(), twice.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      EXPECT_EQ(out[i].p, twice[i].p);
      EXPECT_EQ(out[i].q.coeffs(), twice[i].q.coeffs());
    }
    EXPECT_EQ(out.front().p, path.front().p);
    EXPECT_EQ(out.back().p, path.back().p);
    EXPECT_LT(pathLength(space, out), before) << "seed " << seed;
    for (std::size_t i = 0; i + 1 < out.size(); ++i) {
      EXPECT_TRUE(p.checker->checkMotion(out[i], out[i + 1]))
          << "seed " << seed << " segment " << i;
      EXPECT_TRUE(p.checker->checkMotion(out[i], out[i + 1], 0.1)) << "seed " << seed;
    }
    // simplifyChecked: the same path (the same draws), which passes the whole re-check.
    Rng checked_rng(seed);
    std::vector<Pose> checked = path;
    ASSERT_TRUE(simplifyChecked(*p.checker, checked, checked_rng, options)) << "seed " << seed;
    ASSERT_EQ(checked.size(), out.size());
    for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(checked[i].p, out[i].p);
    EXPECT_TRUE(invalidSegments(*p.checker, checked, 0.1, 2).empty());
  }
}

// On the free side of the wall the optimum is the straight motion between the endpoints: the
// simplification reaches it exactly. No rounds: the path as it was.
TEST(PathTools, SimplifyStraightensAFreePathAndZeroRoundsKeepIt) {
  const auto p = testing::wallWithHole();
  std::vector<Pose> path;
  for (int i = 0; i <= 6; ++i)
    path.push_back(turnedAt(1 + 0.5 * i, 2 + (i % 2), 2 + 0.2 * i, 0.3 * (i % 3)));
  Rng rng(3);
  const auto out = simplifyPath(*p.checker, path, rng, {.rounds = 5});
  ASSERT_EQ(out.size(), 2U);
  EXPECT_DOUBLE_EQ(pathLength(p.checker->space(), out),
                   p.checker->space().distance(path.front(), path.back()));
  // A fixed number of tries per step reaches it too.
  Rng fixed(3);
  EXPECT_EQ(simplifyPath(*p.checker, path, fixed, {.rounds = 5, .attempts = 30}).size(), 2U);
  Rng rng0(3);
  EXPECT_EQ(simplifyPath(*p.checker, path, rng0, {.rounds = 0}).size(), path.size());
}

TEST(PathTools, InvalidSegmentsNamesEachCrossingAndIgnoresThreadCount) {
  const auto p = testing::wallWithHole();
  const std::vector<Pose> path = {at(2, 2, 2), at(3, 2, 2), at(8, 2, 2), at(8, 5, 5), at(2, 8, 8)};
  const std::vector<std::size_t> expected = {1, 3};
  EXPECT_EQ(invalidSegments(*p.checker, path, 1.0, 1), expected);
  EXPECT_EQ(invalidSegments(*p.checker, path, 0.1, 2), expected);
  EXPECT_TRUE(invalidSegments(*p.checker, {at(2, 2, 2), at(3, 3, 3)}, 0.1, 2).empty());
}

TEST(PathTools, InvalidSegmentsAgreesWithCheckMotionOnRandomPaths) {
  // Oracle: for random rotating paths through the wall, the split-by-state check names exactly
  // the segments checkMotion rejects, on 1-3 threads, with the same state-check count.
  // With and without the voxel certificate (certified motions have no states to check).
  for (bool certify : {false, true}) {
    const auto p = testing::wallWithHole(3.0, 0.4);
    const Aabb box = testing::cube(0, 10);
    std::unique_ptr<const CertifiedChecker> certified;
    if (certify) {
      VoxelConfig vc;
      vc.cells_longest_axis = 48;
      certified = std::make_unique<const CertifiedChecker>(
          *p.checker, std::make_shared<const ClearanceCertifier>(
                          std::make_shared<const VoxelMap>(buildVoxelMap(p.world, box, vc)),
                          robotRadii(p.robot).circumscribed, p.world.bounds()));
    }
    const CollisionChecker& checker =
        certified ? static_cast<const CollisionChecker&>(*certified) : *p.checker;
    Rng rng(21);
    std::uint64_t certified_motions = 0;  // motions checkMotion certified whole
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<Pose> path;
      const int n = 2 + static_cast<int>(rng.below(6));
      while (static_cast<int>(path.size()) < n) {
        // Long random segments (they cross the wall) and short steps (certifiable away from it).
        Pose x{rng.inBox(box), rng.rotation()};
        if (!path.empty() && rng.uniform01() < 0.5)
          x.p = (path.back().p +
                 Vec3(rng.uniform01() - 0.5, rng.uniform01() - 0.5, rng.uniform01() - 0.5))
                    .cwiseMax(box.min)
                    .cwiseMin(box.max);
        if (checker.isValid(x)) path.push_back(x);
      }
      for (double scale : {1.0, 0.1}) {
        std::vector<std::size_t> expected;
        const std::uint64_t certified0 = checker.counters().certified_motions;
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
          if (!checker.checkMotion(path[i], path[i + 1], scale)) expected.push_back(i);
        certified_motions += checker.counters().certified_motions - certified0;
        std::uint64_t checks = 0;
        for (unsigned threads : {1u, 2u, 3u}) {
          const std::uint64_t checks0 = checker.counters().state_checks;
          EXPECT_EQ(invalidSegments(checker, path, scale, threads), expected)
              << "trial " << trial << " scale " << scale << " threads " << threads;
          if (threads == 1) checks = checker.counters().state_checks - checks0;
          EXPECT_EQ(checker.counters().state_checks - checks0, checks) << "threads " << threads;
        }
      }
    }
    if (certify) {
      EXPECT_GT(certified_motions, 0u);
    }
  }
}

TEST(PathTools, FineResolutionCatchesWhatTheCoarseOneTunnelsThrough) {
  // Closed thin wall, tiny robot, coarse resolution (0.2 of the diagonal = 3.5 per step).
  const auto p = testing::wallWithHole(0.0, 0.2, 0.1, 0.2);
  const std::vector<Pose> path = {at(4.0, 5, 5), at(6.0, 5, 5)};
  EXPECT_TRUE(p.checker->checkMotion(path[0], path[1]));  // tunnels: 1 segment, only ends
  EXPECT_EQ(invalidSegments(*p.checker, path, 0.1, 1), std::vector<std::size_t>{0});
}

}  // namespace
}  // namespace voxprm
