// CollisionChecker: FCL against a brute-force triangle-triangle oracle, OMPL.app's surface
// semantics, bounds, OMPL's motion validator (segment count, bisection order, early exit,
// finer resolution) and concurrent use.
#include "voxprm/collision/collision_checker.h"
#include "voxprm/collision/mesh_checker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "triangle_oracle.h"
#include "voxprm/core/error.h"
#include "voxprm/core/parallel.h"
#include "voxprm/core/rng.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm {
namespace {

using test::bruteForceContact;

TriangleMesh randomTriangles(Rng& rng, int count, double centre_half, double size_half) {
  TriangleMesh m;
  for (int i = 0; i < count; ++i) {
    const Vec3 c(rng.uniform(-centre_half, centre_half), rng.uniform(-centre_half, centre_half),
                 rng.uniform(-centre_half, centre_half));
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    for (int k = 0; k < 3; ++k)
      m.vertices.push_back(c + Vec3(rng.uniform(-size_half, size_half),
                                    rng.uniform(-size_half, size_half),
                                    rng.uniform(-size_half, size_half)));
    m.triangles.push_back({base, base + 1, base + 2});
  }
  return m;
}

Aabb cube(double half) { return Aabb{Vec3::Constant(-half), Vec3::Constant(half)}; }

Pose at(double x, double y, double z) { return Pose{Vec3(x, y, z), Quat::Identity()}; }

struct OracleCase {
  const char* name;
  int robot_triangles, world_triangles, meshes, poses;
  double robot_spread, world_spread, triangle_half, pose_half;
};

class CollisionOracle : public testing::TestWithParam<OracleCase> {};

TEST_P(CollisionOracle, FclAgreesWithBruteForceOnRandomTriangles) {
  const OracleCase& p = GetParam();
  Rng rng(20260101);
  constexpr double kEps = 1e-4;  // answers that flip under this nudge are near-touching: skipped
  int compared = 0, contacts = 0, skipped = 0;
  for (int mesh = 0; mesh < p.meshes; ++mesh) {
    const TriangleMesh robot =
        randomTriangles(rng, p.robot_triangles, p.robot_spread, p.triangle_half);
    const TriangleMesh world =
        randomTriangles(rng, p.world_triangles, p.world_spread, p.triangle_half);
    // The same problem seen in a rotated and shifted world frame must give the same answers.
    const Pose g{Vec3(3.0, -1.0, 2.0), rng.rotation()};
    const TriangleMesh world_g = world.transformed(g);
    const MeshChecker checker(robot, world, Se3Space(cube(10)));
    const MeshChecker checker_g(robot, world_g, Se3Space(cube(10)));
    for (int k = 0; k < p.poses; ++k) {
      const Pose x{
          Vec3(rng.uniform(-p.pose_half, p.pose_half), rng.uniform(-p.pose_half, p.pose_half),
               rng.uniform(-p.pose_half, p.pose_half)),
          rng.rotation()};
      const bool oracle = bruteForceContact(robot, world, x);
      bool stable = true;
      for (int axis = 0; axis < 3 && stable; ++axis)
        for (double s : {-kEps, kEps}) {
          Pose y = x;
          y.p[axis] += s;
          if (bruteForceContact(robot, world, y) != oracle) stable = false;
        }
      if (!stable) {
        ++skipped;
        continue;
      }
      ++compared;
      contacts += oracle;
      ASSERT_EQ(checker.inContact(x), oracle) << "mesh " << mesh << " pose " << k;
      const Pose gx{g.q * x.p + g.p, g.q * x.q};
      ASSERT_EQ(checker_g.inContact(gx), oracle) << "rotated world, mesh " << mesh << " pose " << k;
    }
  }
  // Both answers are well represented and only a sliver of cases was ambiguous.
  EXPECT_GT(contacts, compared / 10);
  EXPECT_LT(contacts, compared * 9 / 10);
  EXPECT_LT(skipped, (compared + skipped) / 50);
}

INSTANTIATE_TEST_SUITE_P(RandomMeshes, CollisionOracle,
                         testing::Values(OracleCase{"few", 3, 6, 40, 250, 0.3, 1.0, 0.5, 1.0},
                                         OracleCase{"many", 20, 60, 6, 150, 0.5, 1.5, 0.3, 1.5}),
                         [](const testing::TestParamInfo<OracleCase>& info) {
                           return std::string(info.param.name);
                         });

TEST(CollisionContact, TouchingFacesAreContacts) {
  // A unit square robot face exactly on a world face: FCL reports the touching as contact,
  // as it does for OMPL.app (a pose resting on a wall is invalid).
  const TriangleMesh robot = makeBox(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5));
  const TriangleMesh world = makeBox(Vec3(0.5, -2, -2), Vec3(1.5, 2, 2));
  const MeshChecker checker(robot, world, Se3Space(cube(10)));
  EXPECT_TRUE(checker.inContact(at(0, 0, 0)));
  EXPECT_FALSE(checker.inContact(at(-0.01, 0, 0)));
  EXPECT_TRUE(checker.inContact(at(0.01, 0, 0)));
}

// ---- Synthetic world: a wall at x in [-0.1, 0.1] with a square hole |y|, |z| < 1 -------------

TriangleMesh wallWithHole() {
  constexpr double t = 0.1, h = 1.0, e = 4.0;
  TriangleMesh w = makeBox(Vec3(-t, -e, -e), Vec3(t, -h, e));
  w.append(makeBox(Vec3(-t, h, -e), Vec3(t, e, e)));
  w.append(makeBox(Vec3(-t, -h, -e), Vec3(t, h, -h)));
  w.append(makeBox(Vec3(-t, -h, h), Vec3(t, h, e)));
  return w;
}

TriangleMesh boxRobot(double half) { return makeBox(Vec3::Constant(-half), Vec3::Constant(half)); }

TEST(CollisionChecker, WallWithHole) {
  const MeshChecker c(boxRobot(0.3), wallWithHole(), Se3Space(cube(5)));
  EXPECT_EQ(c.classify(at(0, 0, 0)), Validity::kValid);
  EXPECT_TRUE(c.isValid(Pose{Vec3::Zero(), Quat(Eigen::AngleAxisd(0.7, Vec3::UnitX()))}));
  EXPECT_EQ(c.classify(at(0, 2, 0)), Validity::kInContact);
  EXPECT_EQ(c.classify(at(0, 0.9, 0)), Validity::kInContact);  // straddles the hole's edge
  EXPECT_EQ(c.classify(at(0, 0, -0.8)), Validity::kInContact);
  EXPECT_EQ(c.classify(at(-2, 2, 0)), Validity::kValid);
  EXPECT_EQ(c.classify(at(0.5, 2, 0)), Validity::kValid);
  // A square that fits the hole straight, rotated 45 degrees about x, no longer fits.
  const MeshChecker big(boxRobot(0.9), wallWithHole(), Se3Space(cube(5)));
  EXPECT_TRUE(big.isValid(at(0, 0, 0)));
  EXPECT_FALSE(big.isValid(
      Pose{Vec3::Zero(), Quat(Eigen::AngleAxisd(std::numbers::pi / 4, Vec3::UnitX()))}));
  EXPECT_EQ(c.counters().state_checks, 7u);
  EXPECT_EQ(c.counters().fcl_calls, 7u);
}

TEST(CollisionChecker, SurfaceSemanticsRobotInsideClosedObstacleIsValid) {
  // OMPL.app checks surfaces only: wholly inside a closed box is not a contact.
  const MeshChecker c(boxRobot(0.1), makeBox(Vec3::Constant(-1), Vec3::Constant(1)),
                      Se3Space(cube(5)));
  EXPECT_EQ(c.classify(at(0, 0, 0)), Validity::kValid);
  EXPECT_EQ(c.classify(at(1, 0, 0)), Validity::kInContact);
  EXPECT_EQ(c.classify(at(2, 0, 0)), Validity::kValid);
}

TEST(CollisionChecker, OutOfBoundsIsCheckedBeforeFcl) {
  MeshChecker c(boxRobot(0.3), wallWithHole(), Se3Space(cube(5)));
  EXPECT_EQ(c.classify(at(5.5, 0, 0)), Validity::kOutOfBounds);
  EXPECT_EQ(c.classify(at(0, 0, -5.01)), Validity::kOutOfBounds);
  EXPECT_FALSE(c.isValid(at(-6, 2, 0)));  // in the wall's plane but outside the volume
  Pose not_unit = at(2, 0, 0);
  not_unit.q.coeffs() << 0, 0, 0, 1.1;
  EXPECT_EQ(c.classify(not_unit), Validity::kOutOfBounds);
  EXPECT_EQ(c.counters().fcl_calls, 0u);
  EXPECT_EQ(c.counters().state_checks, 4u);
  // On the bounds is inside (OMPL's satisfiesBounds is inclusive).
  EXPECT_EQ(c.classify(at(5, 5, 5)), Validity::kValid);
  EXPECT_EQ(c.counters().fcl_calls, 1u);
}

TEST(CollisionChecker, MotionThroughWallIsInvalidThroughHoleValid) {
  const MeshChecker c(boxRobot(0.3), wallWithHole(), Se3Space(cube(5)));
  EXPECT_FALSE(c.checkMotion(at(-2, 2, 0), at(2, 2, 0)));
  EXPECT_TRUE(c.checkMotion(at(-2, 0, 0), at(2, 0, 0)));
  EXPECT_TRUE(c.checkMotion(at(-2, 2, 0), at(-2, 2, 3)));
  EXPECT_EQ(c.counters().motion_checks, 3u);

  // In order along the motion, the first invalid state is the first sample whose box reaches the
  // wall face at x = -0.1, i.e. whose centre passes x = -0.4.
  const Pose a = at(-2, 2, 0), b = at(2, 2, 0);
  const MotionFault f = c.firstInvalid(a, b);
  ASSERT_FALSE(f.valid);
  EXPECT_EQ(f.segments, c.space().validSegmentCount(a, b));
  EXPECT_EQ(f.reason, Validity::kInContact);
  EXPECT_DOUBLE_EQ(f.t, static_cast<double>(f.index) / f.segments);
  EXPECT_GT(f.pose.p.x(), -0.4);
  EXPECT_LE(f.pose.p.x() - 4.0 / f.segments, -0.4);
  EXPECT_DOUBLE_EQ(c.firstInvalidFraction(a, b), static_cast<double>(f.index - 1) / f.segments);
  EXPECT_EQ(c.firstInvalidFraction(at(-2, 0, 0), at(2, 0, 0)), 1.0);
  // Out of bounds along the way is reported as such.
  const MotionFault out = c.firstInvalid(at(4, 0, 0), at(6, 0, 0));
  ASSERT_FALSE(out.valid);
  EXPECT_EQ(out.reason, Validity::kOutOfBounds);
  EXPECT_GT(out.pose.p.x(), 5.0);
}

TEST(CollisionChecker, SegmentCountFollowsOmplAndScales) {
  const MeshChecker c(boxRobot(0.3), wallWithHole(), Se3Space(cube(5)));
  const double lvs = 0.01 * std::sqrt(300.0);  // 0.01 of the bounds' diagonal
  ASSERT_NEAR(c.space().translationSegment(), lvs, 1e-12);
  const Pose a = at(-2, 2, 0), b = at(2, 2, 0);
  EXPECT_EQ(c.segmentCount(a, b), c.space().validSegmentCount(a, b));
  EXPECT_EQ(c.segmentCount(a, b), static_cast<unsigned>(std::ceil(4.0 / lvs)));
  EXPECT_EQ(c.segmentCount(a, b, 0.1), static_cast<unsigned>(std::ceil(4.0 / (0.1 * lvs))));
  // Rotation only, 1 rad about z: OMPL's SO(3) distance is half the angle, lvs 0.01 * pi / 2.
  const Pose r{Vec3(-2, 2, 0), Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ()))};
  EXPECT_EQ(c.segmentCount(a, r), 32u);
  EXPECT_EQ(c.segmentCount(a, r, 0.1), 319u);
  EXPECT_EQ(c.segmentCount(a, a), 1u);
  EXPECT_EQ(c.segmentCount(a, a, 0.1), 1u);
  EXPECT_THROW((void)c.checkMotion(a, b, 0.0), InternalError);
  EXPECT_THROW((void)c.segmentCount(a, b, -1.0), InternalError);
}

TEST(CollisionChecker, DescribesValidity) {
  EXPECT_STREQ(describe(Validity::kValid), "valid");
  EXPECT_STREQ(describe(Validity::kOutOfBounds), "out of bounds");
  EXPECT_STREQ(describe(Validity::kInContact), "in contact");
}

// A thin wall (0.01 thick, spanning y, z in [-4, 4]) at x = x0 and a tiny box robot.
TriangleMesh thinWall(double x0) {
  return makeBox(Vec3(x0 - 0.005, -4, -4), Vec3(x0 + 0.005, 4, 4));
}

TEST(CollisionChecker, FinerResolutionCatchesWhatTheDefaultSkips) {
  const Se3Space space(cube(5));
  const Pose a = at(-1, 2, 0), b = at(1, 2, 0);
  const unsigned n = space.validSegmentCount(a, b);
  ASSERT_GE(n, 4u);
  // Put the wall half-way between samples n/2 and n/2 + 1: the robot (0.04 wide) at either
  // sample clears it, since a step is 2/n > 0.04 + 0.01.
  const double step = 2.0 / n;
  ASSERT_GT(step / 2, 0.02 + 0.005);
  const double x0 = space.interpolate(a, b, (n / 2 + 0.5) / n).p.x();
  const MeshChecker c(boxRobot(0.02), thinWall(x0), space);
  ASSERT_FALSE(c.isValid(at(x0, 2, 0)));   // the wall is there
  EXPECT_TRUE(c.checkMotion(a, b));        // but the default resolution steps over it
  EXPECT_FALSE(c.checkMotion(a, b, 0.1));  // 10x finer lands on it
  const MotionFault f = c.firstInvalid(a, b, 0.1);
  ASSERT_FALSE(f.valid);
  EXPECT_EQ(f.segments, c.segmentCount(a, b, 0.1));
  EXPECT_NEAR(f.pose.p.x(), x0, 0.025 + 2.0 / f.segments);
  EXPECT_EQ(c.firstInvalidFraction(a, b), 1.0);
}

TEST(CollisionChecker, MotionChecksFollowOmplBisectionOrder) {
  // OMPL's queue over (1, 11) for n = 12: mid 6, then (1,5) -> 3, (7,11) -> 9, (1,2) -> 1,
  // (4,5) -> 4, (7,8) -> 7, (10,11) -> 10, then the singletons 2, 5, 8, 11.
  const std::vector<unsigned> order = {6, 3, 9, 1, 4, 7, 10, 2, 5, 8, 11};
  const Se3Space space(cube(5));
  const double d = 11.5 * space.translationSegment();
  const Pose a = at(-d / 2, 2, 0), b = at(d / 2, 2, 0);
  ASSERT_EQ(space.validSegmentCount(a, b), 12u);
  for (unsigned k = 1; k <= 11; ++k) {
    const double xk = space.interpolate(a, b, k / 12.0).p.x();
    MeshChecker c(boxRobot(0.02), thinWall(xk), space);
    EXPECT_FALSE(c.checkMotion(a, b));
    const auto pos = std::find(order.begin(), order.end(), k) - order.begin();
    // b, then the interior states up to and including k.
    const std::uint64_t checks = c.counters().state_checks;
    EXPECT_EQ(checks, static_cast<std::uint64_t>(pos) + 2) << "wall at sample " << k;
    const MotionFault f = c.firstInvalid(a, b);
    EXPECT_EQ(f.index, k);
    EXPECT_EQ(c.counters().state_checks - checks, k);
  }
  // A free motion checks b and all 11 interior states; an invalid b stops at once.
  const MeshChecker free_c(boxRobot(0.02), thinWall(4.5), space);
  EXPECT_TRUE(free_c.checkMotion(a, b));
  EXPECT_EQ(free_c.counters().state_checks, 12u);
  const MeshChecker end_c(boxRobot(0.02), thinWall(d / 2), space);
  EXPECT_FALSE(end_c.checkMotion(a, b));
  EXPECT_EQ(end_c.counters().state_checks, 1u);
  EXPECT_EQ(end_c.counters().motion_checks, 1u);
}

TEST(CollisionChecker, ConcurrentCallsAgreeWithSingleThreaded) {
  Rng rng(7);
  TriangleMesh world = wallWithHole();
  world.append(randomTriangles(rng, 300, 4.5, 0.4));
  MeshChecker c(boxRobot(0.3), world, Se3Space(cube(5)));
  std::vector<Pose> poses(1500);
  for (auto& x : poses) x = Pose{rng.inBox(cube(5.2)), rng.rotation()};
  std::vector<Validity> expected(poses.size());
  std::vector<char> expected_motion(poses.size() - 1);
  for (std::size_t i = 0; i < poses.size(); ++i) expected[i] = c.classify(poses[i]);
  for (std::size_t i = 0; i + 1 < poses.size(); ++i)
    expected_motion[i] = c.checkMotion(poses[i], poses[i + 1], 0.5);
  const auto counts = std::count(expected.begin(), expected.end(), Validity::kInContact);
  ASSERT_GT(counts, 100);
  ASSERT_GT(std::count(expected.begin(), expected.end(), Validity::kValid), 100);
  ASSERT_GT(std::count(expected.begin(), expected.end(), Validity::kOutOfBounds), 10);
  ASSERT_GT(std::count(expected_motion.begin(), expected_motion.end(), 1), 5);

  constexpr unsigned kThreads = 4;
  const CheckCounters before = c.counters();
  std::vector<std::vector<Validity>> got(kThreads, std::vector<Validity>(poses.size()));
  std::vector<std::vector<char>> got_motion(kThreads, std::vector<char>(poses.size() - 1));
  // Every thread checks every pose, each starting at a different offset.
  parallelBlocks(kThreads, kThreads, [&](std::size_t begin, std::size_t end, unsigned) {
    for (std::size_t t = begin; t < end; ++t) {
      const std::size_t n = poses.size(), off = t * n / kThreads;
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t i = (j + off) % n;
        got[t][i] = c.classify(poses[i]);
        if (i + 1 < n) got_motion[t][i] = c.checkMotion(poses[i], poses[i + 1], 0.5);
      }
    }
  });
  for (unsigned t = 0; t < kThreads; ++t) {
    EXPECT_EQ(got[t], expected) << "thread " << t;
    EXPECT_EQ(got_motion[t], expected_motion) << "thread " << t;
  }
  // Each thread repeated the single-threaded pass, whose counts are `before` (the checker was
  // new): the atomic counters lost nothing.
  const CheckCounters counted = c.counters() - before;
  EXPECT_EQ(counted.motion_checks, kThreads * (poses.size() - 1));
  CheckCounters::forEachField([&](const char* name, std::uint64_t CheckCounters::*f) {
    EXPECT_EQ(counted.*f, kThreads * (before.*f)) << name;
  });
}

}  // namespace
}  // namespace voxprm
