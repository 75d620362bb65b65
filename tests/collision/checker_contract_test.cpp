// The contract every CollisionChecker keeps, checked on each implementation: the FCL mesh
// checker, a fake ball-among-boxes checker, and the certified decorator over each of them.
// Oracles: a motion is valid exactly when all n states i/n (i = 1..n) are (by a reference
// checker that shares no state with the one under test), checkEdge agrees with checkMotion from
// a valid pose, firstInvalid names the first invalid state in order; and the counts add up
// (a valid motion's states are each checked or skipped, never both).
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "../support/fake_checker.h"
#include "voxprm/collision/certified_checker.h"
#include "voxprm/collision/clearance_certifier.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/rng.h"
#include "voxprm/geometry/robot_radii.h"
#include "voxprm/geometry/sphere_tree.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {
namespace {

const Aabb kBounds{Vec3::Zero(), Vec3::Constant(10)};

// Three solid boxes in the 10^3 space: a wall with a gap, and a pillar.
std::vector<Aabb> worldBoxes() {
  return {Aabb{Vec3(4.8, 0, 0), Vec3(5.2, 10, 4)}, Aabb{Vec3(4.8, 0, 6), Vec3(5.2, 10, 10)},
          Aabb{Vec3(7, 2, 2), Vec3(8, 3, 8)}};
}

TriangleMesh worldMesh() {
  TriangleMesh m;
  for (const Aabb& b : worldBoxes()) m.append(makeBox(b.min, b.max));
  return m;
}

std::shared_ptr<const ClearanceCertifier> certifierOf(const TriangleMesh& world, double radius,
                                                      SphereTree spheres) {
  VoxelConfig vc;
  vc.cells_longest_axis = 40;
  return std::make_shared<const ClearanceCertifier>(
      std::make_shared<const VoxelMap>(buildVoxelMap(world, kBounds, vc)), radius, world.bounds(),
      std::move(spheres));
}

// One checker under test and a reference that decides single poses independently of it.
struct Subject {
  std::vector<std::shared_ptr<const void>> keep;  // what the checker refers to
  const CollisionChecker* checker{nullptr};
  std::function<bool(const Pose&)> valid;  // the reference
  bool proofs{false};                      // whether the checker skips states it has proven
};

struct Kind {
  const char* name;
  std::function<Subject()> make;
};

Subject meshSubject(bool certified) {
  Subject s;
  const auto space = std::make_shared<const Se3Space>(kBounds, Se3Weights{}, 0.01);
  const auto robot =
      std::make_shared<const TriangleMesh>(makeBox(Vec3(-0.6, -0.2, -0.2), Vec3(0.6, 0.2, 0.2)));
  const auto world = std::make_shared<const TriangleMesh>(worldMesh());
  const auto mesh = std::make_shared<const MeshChecker>(*robot, *world, *space);
  const auto reference = std::make_shared<const MeshChecker>(*robot, *world, *space);
  s.keep = {space, robot, world, mesh, reference};
  s.checker = mesh.get();
  if (certified) {
    const auto c = std::make_shared<const CertifiedChecker>(
        *mesh,
        certifierOf(*world, robotRadii(*robot).circumscribed, buildSphereTree(*robot, 0.25)));
    s.keep.push_back(c);
    s.checker = c.get();
    s.proofs = true;
  }
  s.valid = [reference](const Pose& x) { return reference->isValid(x); };
  return s;
}

Subject fakeSubject(bool certified) {
  Subject s;
  const Se3Space space(kBounds, Se3Weights{}, 0.01);
  const auto fake = std::make_shared<const testing::FakeBallChecker>(0.4, worldBoxes(), space);
  s.keep = {fake};
  s.checker = fake.get();
  if (certified) {
    const auto world = std::make_shared<const TriangleMesh>(worldMesh());
    const auto c = std::make_shared<const CertifiedChecker>(*fake, certifierOf(*world, 0.4, {}));
    s.keep.push_back(world);
    s.keep.push_back(c);
    s.checker = c.get();
    s.proofs = true;
  }
  s.valid = [fake](const Pose& x) { return fake->validByHand(x); };
  return s;
}

class CheckerContract : public ::testing::TestWithParam<Kind> {};

TEST_P(CheckerContract, StatesAgreeWithTheReference) {
  const Subject s = GetParam().make();
  Rng rng(31);
  int valid = 0;
  for (int i = 0; i < 2000; ++i) {
    const Pose x{rng.inBox(Aabb{Vec3::Constant(-0.5), Vec3::Constant(10.5)}), rng.rotation()};
    const CheckCounters before = s.checker->counters();
    const Validity v = s.checker->classify(x);
    ASSERT_EQ(v == Validity::kValid, s.valid(x)) << i;
    ASSERT_EQ(v == Validity::kOutOfBounds, !s.checker->space().satisfiesBounds(x)) << i;
    ASSERT_EQ((s.checker->counters() - before).state_checks, 1u);
    // settle answers only what it is sure of, and counts one state check too.
    const auto settled = s.checker->settle(x);
    if (settled) {
      ASSERT_EQ(*settled, v == Validity::kValid) << i;
    }
    ASSERT_EQ((s.checker->counters() - before).state_checks, 2u);
    if (v != Validity::kOutOfBounds) {
      ASSERT_EQ(s.checker->inContact(x), v == Validity::kInContact);
    }
    valid += v == Validity::kValid;
  }
  EXPECT_GT(valid, 500);
  EXPECT_LT(valid, 1900);
}

TEST_P(CheckerContract, MotionsAreValidExactlyWhenEveryStateIs) {
  const Subject s = GetParam().make();
  const CollisionChecker& c = *s.checker;
  const Se3Space& space = c.space();
  Rng rng(32);
  int valid_motions = 0, invalid_motions = 0, skipped = 0;
  for (int trial = 0; trial < 400;) {
    const Pose a{rng.inBox(kBounds), rng.rotation()};
    if (!s.valid(a)) continue;
    ++trial;
    // Long motions (most cross a wall) and short ones (most free).
    Pose b{rng.inBox(kBounds), rng.rotation()};
    if (trial % 2) b.p = (a.p + 0.3 * (b.p - a.p)).eval();
    for (double scale : {1.0, 0.5}) {
      const unsigned n = c.segmentCount(a, b, scale);
      ASSERT_EQ(n, segmentCount(space, a, b, scale));
      unsigned first_invalid = 0;  // the reference: the first i in 1..n whose state is invalid
      for (unsigned i = 1; i <= n && first_invalid == 0; ++i)
        if (!s.valid(i == n ? b : space.interpolate(a, b, static_cast<double>(i) / n)))
          first_invalid = i;
      const bool expected = first_invalid == 0;
      const CheckCounters before = c.counters();
      ASSERT_EQ(c.checkMotion(a, b, scale), expected) << "trial " << trial;
      const CheckCounters d = c.counters() - before;
      ASSERT_EQ(d.motion_checks, 1u);
      if (expected) {
        // Every state once: checked or skipped under a proof, or the motion certified whole.
        if (d.certified_motions == 1)
          ASSERT_EQ(d.state_checks + d.skipped_states, 0u);
        else
          ASSERT_EQ(d.state_checks + d.skipped_states, n) << "trial " << trial;
        if (!s.proofs) {
          ASSERT_EQ(d.skipped_states + d.certified_motions, 0u);
        }
        skipped += d.skipped_states > 0;
      } else {
        ASSERT_LE(d.state_checks, n);
      }
      const MotionFault f = c.firstInvalid(a, b, scale);
      ASSERT_EQ(f.valid, expected);
      ASSERT_EQ(f.segments, n);
      ASSERT_EQ(f.index, first_invalid);
      if (!expected) {
        ASSERT_DOUBLE_EQ(f.t, static_cast<double>(first_invalid) / n);
        ASSERT_DOUBLE_EQ(c.firstInvalidFraction(a, b, scale),
                         static_cast<double>(first_invalid - 1) / n);
      }
      // From a valid end, checkEdge gives checkMotion's answer without checking b again.
      if (scale == 1.0 && s.valid(b)) {
        const CheckCounters e0 = c.counters();
        ASSERT_EQ(c.checkEdge(a, b), expected) << "trial " << trial;
        const CheckCounters e = c.counters() - e0;
        if (expected && e.certified_motions == 0) {
          ASSERT_EQ(e.state_checks + e.skipped_states, n - 1);
        }
      }
      (expected ? valid_motions : invalid_motions)++;
    }
  }
  EXPECT_GT(valid_motions, 100);
  EXPECT_GT(invalid_motions, 100);
  if (s.proofs) {
    EXPECT_GT(skipped, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Checkers, CheckerContract,
    ::testing::Values(Kind{"mesh", [] { return meshSubject(false); }},
                      Kind{"certified_mesh", [] { return meshSubject(true); }},
                      Kind{"fake_ball", [] { return fakeSubject(false); }},
                      Kind{"certified_fake_ball", [] { return fakeSubject(true); }}),
    [](const ::testing::TestParamInfo<Kind>& info) { return std::string(info.param.name); });

// A certified checker's counters are its own plus its base's, and it never asks its base for
// the states it proves free: the base's FCL calls are the decorator's only exact tests.
TEST(CertifiedChecker, CountsItsOwnAndItsBasesChecks) {
  const Se3Space space(kBounds, Se3Weights{}, 0.01);
  const testing::FakeBallChecker fake(0.4, worldBoxes(), space);
  EXPECT_TRUE(fake.isValid(Pose{Vec3(1, 1, 1), Quat::Identity()}));  // a set-up check
  const CertifiedChecker certified(fake, certifierOf(worldMesh(), 0.4, {}));
  EXPECT_EQ(certified.counters(), fake.counters());
  Rng rng(33);
  for (int i = 0; i < 500; ++i) (void)certified.isValid(Pose{rng.inBox(kBounds), rng.rotation()});
  const CheckCounters mine = certified.counters() - fake.counters();
  EXPECT_EQ(mine.state_checks, 500u);
  EXPECT_EQ(mine.fcl_calls, 0u);  // the exact tests are counted by the base
  EXPECT_GT(mine.certified_states, 100u);
  EXPECT_EQ(fake.counters().fcl_calls, 1u + 500u - mine.certified_states);
  EXPECT_EQ(fake.counters().state_checks, 1u);
}

}  // namespace
}  // namespace voxprm
