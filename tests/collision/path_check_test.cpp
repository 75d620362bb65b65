// checkPath / isPathValid on a synthetic wall: counts, and the first invalid state along the
// path against a brute-force scan of every motion's states in order.
#include "voxprm/collision/path_check.h"
#include "voxprm/collision/mesh_checker.h"

#include <gtest/gtest.h>

#include <vector>

#include "voxprm/geometry/mesh.h"

namespace voxprm {
namespace {

Pose at(double x, double y, double z) { return Pose{Vec3(x, y, z), Quat::Identity()}; }

// A slab at x in [-0.1, 0.1], |y|, |z| <= 4, and a 0.6 box robot; bounds [-5, 5]^3.
class PathCheckTest : public testing::Test {
 protected:
  PathCheckTest()
      : checker_(makeBox(Vec3::Constant(-0.3), Vec3::Constant(0.3)),
                 makeBox(Vec3(-0.1, -4, -4), Vec3(0.1, 4, 4)),
                 Se3Space(Aabb{Vec3::Constant(-5), Vec3::Constant(5)})) {}
  MeshChecker checker_;
};

TEST_F(PathCheckTest, ValidPath) {
  const std::vector<Pose> path = {at(-2, 0, 0), at(-2, 4.5, 0), at(2, 4.5, 0), at(2, 0, 0)};
  const PathCheck r = checkPath(checker_, path);
  EXPECT_TRUE(r.valid());
  EXPECT_EQ(r.states, 4u);
  EXPECT_EQ(r.motions, 3u);
  EXPECT_EQ(r.invalid_states, 0u);
  EXPECT_EQ(r.invalid_motions, 0u);
  EXPECT_TRUE(isPathValid(checker_, path));
  EXPECT_TRUE(checkPath(checker_, std::vector<Pose>{}).valid());
  EXPECT_TRUE(checkPath(checker_, std::vector<Pose>{at(1, 1, 1)}).valid());
}

TEST_F(PathCheckTest, FirstCollisionIsTheEarliestAlongThePath) {
  // Motion 0 is free, motion 1 crosses the slab, motion 2 crosses it again, state 3 is inside.
  const std::vector<Pose> path = {at(-2, 0, 0), at(-2, 2, 0), at(2, 2, 0), at(0, 2, 0)};
  const PathCheck r = checkPath(checker_, path);
  ASSERT_FALSE(r.valid());
  EXPECT_EQ(r.invalid_states, 1u);
  EXPECT_EQ(r.invalid_motions, 2u);
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->segment, 1u);
  EXPECT_FALSE(r.first->state);
  EXPECT_EQ(r.first->reason, Validity::kInContact);
  EXPECT_FALSE(isPathValid(checker_, path));

  // Brute force: the first invalid state among states i/n of each motion, in order.
  bool found = false;
  for (std::size_t m = 0; m + 1 < path.size() && !found; ++m) {
    const unsigned n = checker_.segmentCount(path[m], path[m + 1]);
    for (unsigned i = 1; i <= n && !found; ++i) {
      const Pose x = checker_.space().interpolate(path[m], path[m + 1], double(i) / n);
      if (!checker_.isValid(x)) {
        found = true;
        EXPECT_EQ(r.first->segment, m);
        EXPECT_DOUBLE_EQ(r.first->t, double(i) / n);
        EXPECT_TRUE(r.first->pose.p.isApprox(x.p));
      }
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(PathCheckTest, InvalidPathStatesAreReportedAsStates) {
  // The first state is in contact: segment 0 at t = 0.
  const PathCheck a = checkPath(checker_, std::vector<Pose>{at(0, 1, 0), at(-2, 1, 0)});
  ASSERT_TRUE(a.first);
  EXPECT_EQ(a.first->segment, 0u);
  EXPECT_EQ(a.first->t, 0.0);
  EXPECT_EQ(a.first->state, 0u);
  // Leaving the bounds half-way along the last motion: found there, not at the last state.
  const PathCheck b = checkPath(checker_, std::vector<Pose>{at(2, 0, 0), at(3, 0, 0), at(7, 0, 0)});
  ASSERT_TRUE(b.first);
  EXPECT_EQ(b.first->segment, 1u);
  EXPECT_FALSE(b.first->state);
  EXPECT_GT(b.first->t, 0.5);
  EXPECT_LT(b.first->t, 0.6);
  EXPECT_EQ(b.first->reason, Validity::kOutOfBounds);
  EXPECT_GT(b.first->pose.p.x(), 5.0);
  EXPECT_EQ(b.invalid_states, 1u);
  EXPECT_EQ(b.invalid_motions, 1u);
  // The last state is the first one touching the slab: segment n-2 at t = 1, state n-1.
  const PathCheck l = checkPath(checker_, std::vector<Pose>{at(-2, 1, 0), at(-0.35, 1, 0)});
  ASSERT_TRUE(l.first);
  EXPECT_EQ(l.first->segment, 0u);
  EXPECT_EQ(l.first->t, 1.0);
  EXPECT_EQ(l.first->state, 1u);
  // An interior state in contact with both motions around it invalid.
  const PathCheck c =
      checkPath(checker_, std::vector<Pose>{at(0, 4.5, 0), at(0, 3, 0), at(0, 4.6, 0)});
  ASSERT_TRUE(c.first);
  EXPECT_EQ(c.invalid_states, 1u);
  EXPECT_EQ(c.first->segment, 0u);
  EXPECT_LE(c.first->t, 1.0);
}

TEST(PathCheck, FinerScaleCatchesAThinWallBetweenSamples) {
  const Se3Space space(Aabb{Vec3::Constant(-5), Vec3::Constant(5)});
  const Pose a = at(-1, 0, 0), b = at(1, 0, 0);
  const unsigned n = space.validSegmentCount(a, b);
  // Half-way between two samples of the default resolution (a step is 2/n > 0.05).
  const double x0 = space.interpolate(a, b, (n / 2 + 0.5) / n).p.x();
  const MeshChecker c(makeBox(Vec3::Constant(-0.02), Vec3::Constant(0.02)),
                      makeBox(Vec3(x0 - 0.005, -4, -4), Vec3(x0 + 0.005, 4, 4)), space);
  const std::vector<Pose> path = {at(-1, 0, 3), a, b};
  EXPECT_TRUE(isPathValid(c, path));
  EXPECT_TRUE(checkPath(c, path).valid());
  EXPECT_FALSE(isPathValid(c, path, 0.1));
  const PathCheck r = checkPath(c, path, 0.1);
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->segment, 1u);
  EXPECT_NEAR(r.first->pose.p.x(), x0, 0.025 + 2.0 / c.segmentCount(a, b, 0.1));
  EXPECT_LT(r.first->pose.p.x(), x0);  // reached from the -x side
}

}  // namespace
}  // namespace voxprm
