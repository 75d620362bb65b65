#include "voxprm/sampling/uniform_sampler.h"

#include <gtest/gtest.h>

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/error.h"
#include "voxprm/sampling/sampler_registry.h"

namespace voxprm {
namespace {

struct World {
  TriangleMesh robot = makeBox(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  // A slab filling x in [0, 8] of the [0, 10]^3 space, so only x > ~8.5 is free (the robot
  // wholly inside the slab is valid under surface semantics, so the slab is thin in y instead).
  TriangleMesh world;
  Se3Space space{Aabb{Vec3::Zero(), Vec3::Constant(10)}};
  std::unique_ptr<MeshChecker> checker;
  World() {
    for (int i = 0; i < 10; ++i)
      world.append(makeBox(Vec3(0, i + 0.45, 0), Vec3(8, i + 0.55, 10)));  // every metre in y
    checker = std::make_unique<MeshChecker>(robot, world, space);
  }
};

TEST(UniformSampler, ReturnsOnlyValidPosesInBoundsAndCounts) {
  World w;
  UniformSampler sampler(*w.checker);
  EXPECT_EQ(sampler.name(), "uniform");
  Rng rng(5);
  int found = 0;
  for (int i = 0; i < 300; ++i) {
    Pose x;
    if (!sampler.sample(rng, x)) continue;
    ++found;
    ASSERT_TRUE(w.space.satisfiesBounds(x));
    ASSERT_TRUE(w.checker->isValid(x));
  }
  EXPECT_GT(found, 250);
  const SamplerStats& s = sampler.stats();
  EXPECT_EQ(s.calls, 300u);
  EXPECT_EQ(s.successes, static_cast<std::uint64_t>(found));
  EXPECT_GT(s.attempts, s.successes);  // most of the space is blocked
  EXPECT_EQ(s.validity_checks, s.attempts);
}

TEST(UniformSampler, OutputIsAFunctionOfTheStream) {
  World w;
  UniformSampler a(*w.checker), b(*w.checker);
  Rng warm(1);
  Pose scratch;
  for (int i = 0; i < 7; ++i) (void)a.sample(warm, scratch);  // a has history, b has none
  Rng r1(42), r2(42);
  Pose x, y;
  ASSERT_TRUE(a.sample(r1, x));
  ASSERT_TRUE(b.sample(r2, y));
  EXPECT_EQ(x.p, y.p);
  EXPECT_EQ(x.q.coeffs(), y.q.coeffs());
}

TEST(UniformSampler, GivesUpAfterItsAttemptBudget) {
  TriangleMesh robot = makeBox(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  TriangleMesh world = makeBox(Vec3::Constant(-100), Vec3::Constant(100));
  // Bounds so small that the robot always straddles the big box's -x face: nothing is valid.
  const Se3Space space(Aabb{Vec3(-100.1, -1, -1), Vec3(-99.9, 1, 1)});
  MeshChecker checker(robot, world, space);
  UniformSampler sampler(checker, 7);
  Rng rng(3);
  Pose x;
  EXPECT_FALSE(sampler.sample(rng, x));
  EXPECT_EQ(sampler.stats().attempts, 7u);
  EXPECT_EQ(checker.counters().state_checks, 7u);
}

TEST(UniformSampler, DrawsUniformlyInTheBounds) {
  // Free space everywhere (the world is far away): the sample mean is the box centre.
  TriangleMesh robot = makeBox(Vec3::Constant(-0.1), Vec3::Constant(0.1));
  TriangleMesh world = makeBox(Vec3::Constant(50), Vec3::Constant(51));
  const Se3Space space(Aabb{Vec3(-2, 0, 1), Vec3(2, 1, 5)});
  MeshChecker checker(robot, world, space);
  UniformSampler sampler(checker);
  Rng rng(8);
  Vec3 sum = Vec3::Zero();
  constexpr int n = 4000;
  for (int i = 0; i < n; ++i) {
    Pose x;
    ASSERT_TRUE(sampler.sample(rng, x));
    sum += x.p;
  }
  EXPECT_NEAR(sum.x() / n, 0.0, 0.08);
  EXPECT_NEAR(sum.y() / n, 0.5, 0.02);
  EXPECT_NEAR(sum.z() / n, 3.0, 0.08);
  EXPECT_EQ(sampler.stats().attempts, static_cast<std::uint64_t>(n));
}

TEST(SamplerRegistry, MakesTheUniformSampler) {
  World w;
  const SamplerContext ctx{*w.checker, w.robot, w.world, 1};
  StateSamplerAllocator alloc = makeSamplerAllocator("uniform", ctx);
  auto s = alloc();
  EXPECT_EQ(s->name(), "uniform");
}

}  // namespace
}  // namespace voxprm
